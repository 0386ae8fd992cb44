# scc::geometry: CGAL-based formwork, rebars and particle sampling. CGAL stays private:
# no CGAL type appears in a header under include/.
file(GLOB_RECURSE SCC_GEOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(scc_geometry STATIC ${SCC_GEOMETRY_SOURCES})
add_library(scc::geometry ALIAS scc_geometry)
target_include_directories(scc_geometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                        PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(scc_geometry PUBLIC scc::engine PRIVATE CGAL::CGAL scc_build_flags)
