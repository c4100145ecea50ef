# Benchmarks: each bench/bench_*.cpp is an executable that prints a table.
# They are not tests: run them with scripts/bootstrap.sh bench.
file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(source ${benches})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  target_link_libraries(${name} PRIVATE anxfsi)
  target_compile_options(${name} PRIVATE ${ANXFSI_WARNINGS})
  target_compile_definitions(${name} PRIVATE ANXFSI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()
