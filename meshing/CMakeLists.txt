# gmsh (OpenCASCADE) geometry and meshing of the benchmark family. Produces
# serial anxfsi::TetMesh objects (cpp/anxfsi/core/tet_mesh.h).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT sources)
  # Nothing to mesh with yet: keep the target so dependants still configure.
  add_library(anxfsi_meshing INTERFACE)
  return()
endif()
# TetGen fills the cores of the layered meshes (meshing/core_fill.h); it is
# loaded at run time (dlopen), so only its header is needed here.
find_path(TETGEN_INCLUDE_DIR tetgen.h REQUIRED)
# zlib reads gzip-compressed surface files (meshing/surface_io.cpp).
find_package(ZLIB REQUIRED)
add_library(anxfsi_meshing STATIC ${sources})
target_include_directories(anxfsi_meshing PUBLIC ${CMAKE_SOURCE_DIR}
                                                 ${CMAKE_SOURCE_DIR}/cpp ${GMSH_INCLUDE_DIR}
                                                 ${TETGEN_INCLUDE_DIR})
target_link_libraries(anxfsi_meshing PUBLIC ${GMSH_LIBRARY} ${CMAKE_DL_LIBS}
                                            ZLIB::ZLIB)
target_compile_options(anxfsi_meshing PRIVATE ${ANXFSI_WARNINGS})
