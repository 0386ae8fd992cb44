# scc::engine: the simulation core. No Lua, no CGAL.
file(GLOB_RECURSE SCC_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(scc_engine STATIC ${SCC_ENGINE_SOURCES})
add_library(scc::engine ALIAS scc_engine)
target_include_directories(scc_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                      PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(scc_engine PUBLIC Eigen3::Eigen
                                 PRIVATE scc_build_flags ${CHOLMOD_LIBRARY} ${HDF5_C_LIBRARIES})
target_include_directories(scc_engine SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
target_compile_definitions(scc_engine PRIVATE ${HDF5_C_DEFINITIONS} SCC_VERSION="${PROJECT_VERSION}")
if(SCC_OPENMP)
  target_link_libraries(scc_engine PUBLIC OpenMP::OpenMP_CXX)
endif()
