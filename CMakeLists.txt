cmake_minimum_required(VERSION 3.20)
project(sccflow VERSION 0.1.0 LANGUAGES C CXX)

# C is enabled because FindHDF5 probes the C compiler.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)   # engine objects go into the Lua module too
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SCC_BUILD_TESTS "Build the unit and script tests" ON)
option(SCC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SCC_OPENMP "Use OpenMP in the engine kernels" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Lua 5.4 EXACT REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(CGAL REQUIRED)
find_library(CHOLMOD_LIBRARY NAMES cholmod REQUIRED)
find_path(CHOLMOD_INCLUDE_DIR NAMES cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
if(SCC_OPENMP)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
endif()

# hypre (BoomerAMG, solver "amg"): Debian's libhypre-dev is built with MPI (Open MPI).
find_path(HYPRE_INCLUDE_DIR NAMES HYPRE.h PATH_SUFFIXES hypre)
find_library(HYPRE_LIBRARY NAMES HYPRE)
find_package(MPI QUIET COMPONENTS C)
if(HYPRE_INCLUDE_DIR AND HYPRE_LIBRARY AND MPI_C_FOUND)
  set(SCC_HYPRE_FOUND ON)
else()
  set(SCC_HYPRE_FOUND OFF)
endif()
option(SCC_HYPRE "Algebraic multigrid (solver \"amg\") through hypre BoomerAMG" ${SCC_HYPRE_FOUND})
if(SCC_HYPRE AND NOT SCC_HYPRE_FOUND)
  message(FATAL_ERROR "SCC_HYPRE=ON but hypre or MPI was not found (Debian: apt-get install libhypre-dev)")
endif()
message(STATUS "sccflow: hypre BoomerAMG (SCC_HYPRE) ${SCC_HYPRE}")

# Warnings and sanitizers for project targets only (no directory-wide flags).
add_library(scc_build_flags INTERFACE)
target_compile_options(scc_build_flags INTERFACE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
if(SCC_SANITIZE)
  target_compile_options(scc_build_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(scc_build_flags INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(engine)
add_subdirectory(geometry)
add_subdirectory(bindings)

if(SCC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
