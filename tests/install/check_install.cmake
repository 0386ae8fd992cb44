# ctest install.prefix: installs the build into a temporary prefix and uses it as a user would.
#   cmake -DBUILD_DIR=build -DSOURCE_DIR=. -DWORK_DIR=/tmp/x -DLUA=lua5.4 -DCXX=g++ -DGENERATOR="Unix Makefiles"
#         -P tests/install/check_install.cmake
# 1. cmake --install BUILD_DIR --prefix WORK_DIR/prefix, and the files are where docs say;
# 2. the installed sccflow (no source tree, no LUA_PATH): --list shows the installed cases, the
#    libraries come from the prefix, the default case runs 2 steps;
# 3. a stock lua5.4 with LUA_PATH/LUA_CPATH into the prefix runs a 2D L-box for 3 steps;
# 4. a C++ program built with find_package(sccflow) (tests/install/consumer) runs 3 steps.
foreach(v BUILD_DIR SOURCE_DIR WORK_DIR LUA CXX GENERATOR)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "check_install.cmake: -D${v}=... is required")
  endif()
endforeach()
set(P ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

# Runs a command; fails with its output unless it exits 0. Sets OUT to stdout.
# No LUA_PATH, LUA_CPATH or SCC_SCRIPTS from the caller's environment.
function(run what)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=LUA_PATH --unset=LUA_CPATH --unset=SCC_SCRIPTS ${ARGN}
                  WORKING_DIRECTORY ${WORK_DIR} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "install test: ${what} failed (exit ${rc}):\n${ARGN}\n--- stdout\n${out}\n--- stderr\n${err}")
  endif()
  message(STATUS "install test: ${what}: ok\n${out}")
  set(OUT "${out}" PARENT_SCOPE)
endfunction()

function(expect_in text part what)
  string(FIND "${text}" "${part}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "install test: ${what}: expected '${part}' in:\n${text}")
  endif()
endfunction()

# 1. install
run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${P})
foreach(f bin/sccflow lib/lua/5.4/scc.so share/lua/5.4/scc/lbox.lua share/lua/5.4/scc/validation.lua
          share/sccflow/cases/default.lua share/sccflow/cases/lbox_spmp.lua
          share/sccflow/tests_example/test_lbox_heights.lua include/scc/sim/scene.hpp
          lib/libscc_engine.a lib/cmake/sccflow/sccflowConfig.cmake lib/cmake/sccflow/sccflowTargets.cmake)
  if(NOT EXISTS ${P}/${f})
    message(FATAL_ERROR "install test: ${f} is not installed under the prefix ${P}")
  endif()
endforeach()

# 2. the installed program
run("sccflow --list" ${P}/bin/sccflow --list)
expect_in("${OUT}" "cases in ${P}/share/sccflow/cases (installed):" "sccflow --list")
expect_in("${OUT}" "  lbox_spmp " "sccflow --list")
file(WRITE ${WORK_DIR}/where.lua
     "print(package.searchpath('scc.lbox', package.path))\nprint(require('scc').version)\n")
run("sccflow finds the installed libraries" ${P}/bin/sccflow ${WORK_DIR}/where.lua)
expect_in("${OUT}" "${P}/share/lua/5.4/scc/lbox.lua" "require 'scc.lbox' under the installed sccflow")
run("the installed default case" ${P}/bin/sccflow --max-steps 2 --quiet --threads 1 --out ${WORK_DIR}/out)
expect_in("${OUT}" "2 steps" "the default case from the prefix")
if(NOT EXISTS ${WORK_DIR}/out/lbox_spmp_1.xmf)
  message(FATAL_ERROR "install test: the default case wrote no ${WORK_DIR}/out/lbox_spmp_1.xmf")
endif()

# 3. a stock lua5.4 with the prefix on its paths
file(WRITE ${WORK_DIR}/stock.lua [=[
local scc = require "scc"
local lbox = require "scc.lbox"
print(package.searchpath("scc", package.cpath))
print(package.searchpath("scc.lbox", package.path))
local m = scc.materials.table4("concrete_1", { name = "concrete", density = 2300 })
local scene, info = lbox.build(m, { dim = 2, spacing = 0.02, scene = { threads = 1 } })
local r = scene:run{ t_end = 1, max_steps = 3, progress = false }
print(("stock lua5.4: %d particles, %d steps"):format(info.fluid, r.steps))
]=])
run("stock lua5.4" ${CMAKE_COMMAND} -E env "LUA_PATH=${P}/share/lua/5.4/?.lua;;" "LUA_CPATH=${P}/lib/lua/5.4/?.so;;"
    ${LUA} ${WORK_DIR}/stock.lua)
expect_in("${OUT}" "${P}/lib/lua/5.4/scc.so" "stock lua5.4 loads the installed module")
expect_in("${OUT}" "${P}/share/lua/5.4/scc/lbox.lua" "stock lua5.4 loads the installed scc.lbox")
expect_in("${OUT}" "stock lua5.4: 300 particles, 3 steps" "stock lua5.4 run")

# 4. a C++ program with find_package(sccflow)
run("configure the C++ consumer" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/install/consumer -B ${WORK_DIR}/consumer
    -G ${GENERATOR} -DCMAKE_PREFIX_PATH=${P} -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_BUILD_TYPE=Release)
run("build the C++ consumer" ${CMAKE_COMMAND} --build ${WORK_DIR}/consumer)
run("run the C++ consumer" ${WORK_DIR}/consumer/falling_column)
expect_in("${OUT}" "falling_column: 3 steps" "the C++ consumer")
message(STATUS "install test: all ok (prefix ${P})")
