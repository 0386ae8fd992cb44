# The Lua bindings are compiled once as objects and used twice:
#  - the module scc.so that a stock lua5.4 loads with require "scc". It must NOT link liblua:
#    Debian's interpreter exports its own Lua core, and two cores in one process break.
#  - the sccflow program, which links liblua itself.
file(GLOB SCC_BINDING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# Lua parts of the module (scc.test, scc.expect, scc.run_tests) are compiled in as a string, so the
# module needs no file beside it. configure_file re-runs when lua/test.lua changes.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/lua/test.lua SCC_TEST_LUA)
if(SCC_TEST_LUA MATCHES "\\)scc_lua\"")
  message(FATAL_ERROR "bindings/lua/test.lua must not contain the raw-string end )scc_lua\"")
endif()
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/lua/embedded.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_lua.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lua/test.lua)
add_library(scc_lua_objects OBJECT ${SCC_BINDING_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/embedded_lua.cpp)
target_include_directories(scc_lua_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${LUA_INCLUDE_DIR})
target_link_libraries(scc_lua_objects PUBLIC scc::engine scc::geometry PRIVATE scc_build_flags)
target_compile_definitions(scc_lua_objects PRIVATE SCC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SCC_VERSION="${PROJECT_VERSION}")

add_library(scc MODULE $<TARGET_OBJECTS:scc_lua_objects>)
set_target_properties(scc PROPERTIES PREFIX "" OUTPUT_NAME scc LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(scc PRIVATE scc::engine scc::geometry scc_build_flags)
if(NOT SCC_SANITIZE)
  # Lua symbols stay undefined and resolve against the interpreter that loads the module.
  target_link_options(scc PRIVATE -Wl,--allow-shlib-undefined)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/sccflow.cpp)
add_executable(sccflow cli/sccflow.cpp $<TARGET_OBJECTS:scc_lua_objects>)
target_include_directories(sccflow PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${LUA_INCLUDE_DIR})
target_link_libraries(sccflow PRIVATE scc::engine scc::geometry ${LUA_LIBRARIES} scc_build_flags)
# Where an installed sccflow finds its files, relative to the prefix (top-level CMakeLists.txt).
target_compile_definitions(sccflow PRIVATE SCC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                           SCC_INSTALL_BINDIR="${CMAKE_INSTALL_BINDIR}"
                                           SCC_INSTALL_LUADIR="${SCC_LUA_SCRIPT_DIR}"
                                           SCC_INSTALL_CASESDIR="${SCC_DATA_DIR}/cases")
set_target_properties(sccflow PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()
