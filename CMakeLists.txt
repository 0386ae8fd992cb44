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

include(GNUInstallDirs)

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

# Install directories (relative to the prefix; sccflow finds them from its own place, see below).
set(SCC_LUA_MODULE_DIR ${CMAKE_INSTALL_LIBDIR}/lua/5.4 CACHE STRING "Install directory of scc.so (relative to the prefix)")
set(SCC_LUA_SCRIPT_DIR ${CMAKE_INSTALL_DATADIR}/lua/5.4 CACHE STRING "Install directory of the scc/*.lua libraries")
set(SCC_DATA_DIR ${CMAKE_INSTALL_DATADIR}/sccflow)   # cases/, tests_example/

add_subdirectory(engine)
add_subdirectory(geometry)
add_subdirectory(bindings)

# ---- install: cmake --install build --prefix P ------------------------------------------------------
#   P/bin/sccflow                     the program (finds the two directories below from its own place)
#   P/lib/lua/5.4/scc.so              the module, where a stock lua5.4 looks (LUA_CPATH P/lib/lua/5.4/?.so)
#   P/share/lua/5.4/scc/*.lua         the shared Lua libraries (require "scc.lbox"; LUA_PATH P/share/lua/5.4/?.lua)
#   P/share/sccflow/cases/*.lua       the example cases (sccflow --list); tests_example/ the example suite
#   P/include/scc/..., P/lib/libscc_engine.a, P/lib/cmake/sccflow/   find_package(sccflow): scc::engine
set(SCC_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/sccflow)
if(TARGET sccflow)
  install(TARGETS sccflow RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(TARGETS scc LIBRARY DESTINATION ${SCC_LUA_MODULE_DIR})
install(DIRECTORY scripts/scc DESTINATION ${SCC_LUA_SCRIPT_DIR} FILES_MATCHING PATTERN "*.lua")
install(DIRECTORY scripts/cases scripts/tests_example DESTINATION ${SCC_DATA_DIR} FILES_MATCHING PATTERN "*.lua")

# The CMake package: the engine library with its public headers. Its private dependencies that are
# libraries files (HDF5, CHOLMOD, hypre) are recorded by path; the targets it links are found again by
# sccflowConfig.cmake (Eigen3, OpenMP, MPI).
set_target_properties(scc_engine PROPERTIES EXPORT_NAME engine)
set_target_properties(scc_build_flags PROPERTIES EXPORT_NAME build_flags)
install(TARGETS scc_engine scc_build_flags EXPORT sccflowTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY engine/include/scc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT sccflowTargets NAMESPACE scc:: FILE sccflowTargets.cmake DESTINATION ${SCC_CMAKE_DIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/sccflowConfig.cmake.in ${PROJECT_BINARY_DIR}/sccflowConfig.cmake
                              INSTALL_DESTINATION ${SCC_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/sccflowConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/sccflowConfig.cmake ${PROJECT_BINARY_DIR}/sccflowConfigVersion.cmake
        DESTINATION ${SCC_CMAKE_DIR})

if(SCC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
