# scc::engine: the simulation core. No Lua, no CGAL.
file(GLOB_RECURSE SCC_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(NOT SCC_HYPRE)
  list(FILTER SCC_ENGINE_SOURCES EXCLUDE REGEX "/solver/amg_hypre\\.cpp$")
endif()
add_library(scc_engine STATIC ${SCC_ENGINE_SOURCES})
add_library(scc::engine ALIAS scc_engine)
# BUILD_INTERFACE: the installed package (find_package(sccflow)) has the headers under its include/.
target_include_directories(scc_engine PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                      PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CHOLMOD_INCLUDE_DIR})
target_compile_features(scc_engine PUBLIC cxx_std_20)   # the headers use std::span
target_link_libraries(scc_engine PUBLIC Eigen3::Eigen
                                 PRIVATE scc_build_flags ${CHOLMOD_LIBRARY} ${HDF5_C_LIBRARIES})
target_include_directories(scc_engine SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
target_compile_definitions(scc_engine PRIVATE ${HDF5_C_DEFINITIONS} SCC_VERSION="${PROJECT_VERSION}")
if(SCC_OPENMP)
  target_link_libraries(scc_engine PUBLIC OpenMP::OpenMP_CXX)
endif()
if(SCC_HYPRE)
  target_compile_definitions(scc_engine PRIVATE SCC_HAVE_HYPRE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
  target_include_directories(scc_engine SYSTEM PRIVATE ${HYPRE_INCLUDE_DIR})
  target_link_libraries(scc_engine PRIVATE ${HYPRE_LIBRARY} MPI::MPI_C)
endif()
