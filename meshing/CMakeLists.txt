# gmsh (OpenCASCADE) geometry and meshing of the benchmark family. Produces
# serial anxfsi::TetMesh objects (cpp/anxfsi/core/tet_mesh.h).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT sources)
  # Nothing to mesh with yet: keep the target so dependants still configure.
  add_library(anxfsi_meshing INTERFACE)
  return()
endif()
add_library(anxfsi_meshing STATIC ${sources})
target_include_directories(anxfsi_meshing PUBLIC ${CMAKE_SOURCE_DIR}
                                                 ${CMAKE_SOURCE_DIR}/cpp ${GMSH_INCLUDE_DIR})
target_link_libraries(anxfsi_meshing PUBLIC ${GMSH_LIBRARY})
target_compile_options(anxfsi_meshing PRIVATE ${ANXFSI_WARNINGS})
