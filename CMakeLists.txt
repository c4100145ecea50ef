# anxfsi: partitioned FSI for cerebral aneurysms on DOLFINx 0.5.
cmake_minimum_required(VERSION 3.16)
project(anxfsi LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(DOLFINX REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_library(GMSH_LIBRARY NAMES gmsh REQUIRED)
find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)

# Warnings are errors for our own sources (not for FFCx-generated C).
set(ANXFSI_WARNINGS -Wall -Wextra -Werror)

# ASan + UBSan on our own C++ (scripts/bootstrap.sh sanitize, in CI). Only
# C++ is instrumented: FFCx's generated kernels are C, compiled -O2 as usual,
# so assembly does not slow down by the sanitizers' factor in code we neither
# write nor index into ourselves. UBSan aborts on the first report.
option(ANXFSI_SANITIZE "Build anxfsi's C++ with -fsanitize=address,undefined" OFF)
if(ANXFSI_SANITIZE)
  add_compile_options("$<$<COMPILE_LANGUAGE:CXX>:-fsanitize=address,undefined;-fno-sanitize-recover=all;-fno-omit-frame-pointer>")
  add_link_options(-fsanitize=address,undefined)
endif()

# The Debian Python that has ufl/ffcx (the pyenv one on PATH does not).
set(ANXFSI_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with FFCx and UFL")

# Before forms/: a build with tests also compiles the test-only laws.
include(CTest)
add_subdirectory(forms)
add_subdirectory(meshing)
add_subdirectory(cpp)

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
add_subdirectory(bench)
