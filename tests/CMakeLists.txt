# Each tests/test_*.cpp is one GoogleTest executable. Its header comments say
# how ctest runs it:
#   // ctest-ranks: 1 2      MPI sizes to run at (default: 1)
#   // ctest-labels: long    labels (the default suite excludes "long")
#   // ctest-timeout: 600    seconds (default 300)
#   // ctest-libs: anxfsi_fluid   libraries to link (default: anxfsi, all)
find_package(GTest REQUIRED)
find_program(MPIEXEC_EXECUTABLE NAMES mpirun mpiexec REQUIRED)
set(ANXFSI_MPIEXEC_FLAGS --allow-run-as-root --oversubscribe --bind-to none)

add_library(anxfsi_test_main STATIC main.cpp)
target_link_libraries(anxfsi_test_main PUBLIC dolfinx GTest::gtest)

file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${tests})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_compile_options(${name} PRIVATE ${ANXFSI_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    ANXFSI_SOURCE_DIR="${CMAKE_SOURCE_DIR}" ANXFSI_BINARY_DIR="${CMAKE_BINARY_DIR}")

  set(ranks 1)
  set(labels "")
  set(timeout 300)
  set(libs anxfsi)
  file(STRINGS ${source} header REGEX "^// ctest-")
  foreach(line ${header})
    if(line MATCHES "^// ctest-ranks:(.*)$")
      separate_arguments(ranks UNIX_COMMAND "${CMAKE_MATCH_1}")
    elseif(line MATCHES "^// ctest-labels:(.*)$")
      separate_arguments(labels UNIX_COMMAND "${CMAKE_MATCH_1}")
    elseif(line MATCHES "^// ctest-timeout: *([0-9]+)")
      set(timeout ${CMAKE_MATCH_1})
    elseif(line MATCHES "^// ctest-libs:(.*)$")
      separate_arguments(libs UNIX_COMMAND "${CMAKE_MATCH_1}")
    endif()
  endforeach()
  target_link_libraries(${name} PRIVATE anxfsi_test_main ${libs})
  foreach(n ${ranks})
    if(n EQUAL 1)
      set(test_name ${name})
      add_test(NAME ${test_name} COMMAND ${name}
               WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    else()
      set(test_name ${name}_np${n})
      add_test(NAME ${test_name}
               COMMAND ${MPIEXEC_EXECUTABLE} ${ANXFSI_MPIEXEC_FLAGS} -n ${n}
                       $<TARGET_FILE:${name}>
               WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    endif()
    set_tests_properties(${test_name} PROPERTIES TIMEOUT ${timeout}
                         PROCESSORS ${n} LABELS "${labels};np${n}")
  endforeach()
endforeach()
