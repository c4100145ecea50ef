# The anxfsi library, one static library per component folder under anxfsi/
# (core, fluid, solid, ...), and the thin drivers.
#
# A component lists the forms and components it needs in
# anxfsi/<component>/DEPENDS (one target per line, e.g. anxfsi_form_fluid).
file(GLOB components LIST_DIRECTORIES true CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/anxfsi/*)
set(ANXFSI_COMPONENTS "")
foreach(dir ${components})
  if(NOT IS_DIRECTORY ${dir})
    continue()
  endif()
  get_filename_component(component ${dir} NAME)
  file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
  if(NOT sources)
    continue()
  endif()
  add_library(anxfsi_${component} STATIC ${sources})
  target_include_directories(anxfsi_${component} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(anxfsi_${component} PUBLIC dolfinx tomlplusplus::tomlplusplus)
  target_compile_options(anxfsi_${component} PRIVATE ${ANXFSI_WARNINGS})
  if(EXISTS ${dir}/DEPENDS)
    file(STRINGS ${dir}/DEPENDS deps REGEX "^[a-z_0-9]+$")
    target_link_libraries(anxfsi_${component} PUBLIC ${deps})
  endif()
  list(APPEND ANXFSI_COMPONENTS anxfsi_${component})
endforeach()

# `anxfsi study --emit slurm` writes a report job that runs this tree's
# postprocess/report.py.
target_compile_definitions(anxfsi_study PRIVATE
  ANXFSI_POSTPROCESS_DIR="${CMAKE_SOURCE_DIR}/postprocess")

# Everything, for the CLI and the tests that span components.
add_library(anxfsi INTERFACE)
target_link_libraries(anxfsi INTERFACE ${ANXFSI_COMPONENTS} anxfsi_meshing)

add_executable(anxfsi_cli drivers/anxfsi.cpp)
set_target_properties(anxfsi_cli PROPERTIES OUTPUT_NAME anxfsi
                      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(anxfsi_cli PRIVATE anxfsi CLI11::CLI11)
target_compile_options(anxfsi_cli PRIVATE ${ANXFSI_WARNINGS})
