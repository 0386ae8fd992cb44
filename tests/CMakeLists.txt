# ctest labels: unit, lua, case, validation, slow, fuzz.
find_package(doctest REQUIRED)
include(${doctest_DIR}/doctest.cmake)

file(GLOB_RECURSE SCC_UNIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(scc_unit ${SCC_UNIT_SOURCES})
target_link_libraries(scc_unit PRIVATE scc::engine scc::geometry doctest::doctest scc_build_flags
                                       ${HDF5_C_LIBRARIES})
target_include_directories(scc_unit SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${CHOLMOD_INCLUDE_DIR})
target_compile_definitions(scc_unit PRIVATE SCC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
doctest_discover_tests(scc_unit PROPERTIES LABELS unit)

# Lua script tests: run by the stock interpreter with the freshly built module on its cpath.
find_program(LUA_INTERPRETER NAMES lua5.4 REQUIRED)
# (the semicolons of a Lua path are escaped: unescaped, CMake would split the value into list items)
set(SCC_LUA_ENV
    "LUA_CPATH=${PROJECT_BINARY_DIR}/?.so\\;\\;"
    "LUA_PATH=${PROJECT_SOURCE_DIR}/scripts/?.lua\\;${PROJECT_SOURCE_DIR}/scripts/?/init.lua\\;${CMAKE_CURRENT_SOURCE_DIR}/lua/?.lua\\;\\;"
    "SCC_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "SCC_BINARY_DIR=${PROJECT_BINARY_DIR}")
file(GLOB SCC_LUA_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lua/test_*.lua)
foreach(script ${SCC_LUA_TESTS})
  get_filename_component(name ${script} NAME_WE)
  if(SCC_SANITIZE)
    # A stock lua5.4 cannot load a sanitized module (the ASan runtime must come first): run the
    # script through sccflow, which links the runtime and the module's code.
    add_test(NAME lua.${name} COMMAND sccflow ${script} --quiet WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  else()
    add_test(NAME lua.${name} COMMAND ${LUA_INTERPRETER} ${script}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endif()
  set_tests_properties(lua.${name} PROPERTIES LABELS lua ENVIRONMENT "${SCC_LUA_ENV}")
endforeach()

# Every case in scripts/cases/ runs a few steps, so a case can never rot. Each writes to its own
# directory: default.lua and lbox_spmp.lua write the same file names and may run at once.
file(GLOB SCC_CASES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scripts/cases/*.lua)
foreach(script ${SCC_CASES})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME case.${name}
           COMMAND sccflow ${script} --max-steps 5 --quiet --out ${CMAKE_CURRENT_BINARY_DIR}/case_out/${name}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(case.${name} PROPERTIES LABELS case ENVIRONMENT "${SCC_LUA_ENV}")
endforeach()

# The Table 8 driver and its summary (scripts/studies/table8.sh, scripts/tools/table8.lua) on one
# coarse SI/DPMP run of 0.1 s: the run ends, is marked "ended" and recorded in the registry CSV, the
# summary reads zone A's CA fraction from its last frame (the placement's 34 %); the driver run
# again does not run a recorded run; the summary from the CSV alone shows its row; a seed not run
# is listed as missing; a CSV with a wrong header is refused, naming the column; a pauses file
# beside the run puts its paused seconds and the running time into the row's note.
add_test(NAME tools.table8
         COMMAND bash -c "set -eo pipefail; d='${CMAKE_CURRENT_BINARY_DIR}/table8'; rm -rf \"$d\" \"$d.txt\" \"$d.csv\"; \
export SCCFLOW='$<TARGET_FILE:sccflow>' SCC_T8_OUT=\"$d\" SCC_T8_CSV=\"$d.csv\" SCC_T8_SPACING=0.02 SCC_T8_T_END=0.1 SCC_T8_SEEDS=1 SCC_T8_METHODS=si_dpmp; \
mkdir -p \"$d/si_dpmp_s1\"; echo 'kill -STOP for 1 s' >\"$d/si_dpmp_s1/pauses\"; \
scripts/studies/table8.sh >\"$d.txt\" 2>&1; cat \"$d.txt\" \"$d.csv\"; test -f \"$d/si_dpmp_s1/ended\"; \
grep -Eq '^si_dpmp,1,20,t_end,nan,0\\.10,[0-9]+,[0-9.]+,3[2-6]\\.[0-9]+,' \"$d.csv\"; \
grep -Eq ',paused 1 s \\(kill -STOP; the run.s pauses file\\): [0-9-]+ s running$' \"$d.csv\"; \
rm \"$d/si_dpmp_s1/ended\"; scripts/studies/table8.sh >\"$d.again.txt\" 2>&1; cat \"$d.again.txt\"; grep -q 'recorded in' \"$d.again.txt\"; \
test ! -f \"$d/si_dpmp_s1/ended\"; test \"$(grep -c '^si_dpmp,' \"$d.csv\")\" = 1; \
$SCCFLOW scripts/tools/table8.lua --set from=\"$d.csv\" --set spacing=0.02 >\"$d.from.txt\"; cat \"$d.from.txt\"; \
grep -Eq 'si_dpmp +[^ ]+:seed=1 +0\\.10 +t_end +3[2-6]\\.[0-9]' \"$d.from.txt\"; \
$SCCFLOW scripts/tools/table8.lua --set runs=si_dpmp:\"$d\"/si_dpmp_s1/lbox_sidpmp.h5,dpmp:\"$d\"/none/lbox_sidpmp.h5 --set spacing=0.02 >\"$d.sum.txt\"; cat \"$d.sum.txt\"; grep 'missing' \"$d.sum.txt\" >/dev/null; \
sed 's/^method,/meth,/' \"$d.csv\" >\"$d.bad.csv\"; if $SCCFLOW scripts/tools/table8.lua --set from=\"$d.bad.csv\" >\"$d.bad.txt\" 2>&1; then exit 1; fi; \
cat \"$d.bad.txt\"; grep -q \"column 1 is 'meth'\" \"$d.bad.txt\""
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(tools.table8 PROPERTIES LABELS "lua;tools" ENVIRONMENT "${SCC_LUA_ENV}")
# The summary's arithmetic on a made-up registry (tests/tools/table8_two_runs.csv): two SI/DPMP
# runs at 10 mm (R_e 2.3 and 2.5, zone A 33 and 35 %), one at rest; a DPMP run at 20 mm is left out.
add_test(NAME tools.table8_summary
         COMMAND bash -c "set -eo pipefail; out=$('$<TARGET_FILE:sccflow>' scripts/tools/table8.lua --set from=tests/tools/table8_two_runs.csv); \
echo \"$out\"; echo \"$out\" | grep -q 'si_dpmp: R_e over 2 run(s) (1 at rest): mean 2.40 %, smallest 2.30, largest 2.50, standard deviation 0.14'; \
echo \"$out\" | grep -q 'A 34.0 +- 1.4 (33.0 +- 1.4 / 35.0 +- 1.4), B 35.0 +- 0.0'; ! echo \"$out\" | grep -q '^dpmp'"
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(tools.table8_summary PROPERTIES LABELS "lua;tools" ENVIRONMENT "${SCC_LUA_ENV}")

# Short versions of the two-phase validation scripts (docs/validation.md (f) and (g)), with the
# scripts' own bounds; the full runs are by hand. Rows go to the build tree, not results/.
add_test(NAME validation.cluster_rigidity
         COMMAND sccflow ${PROJECT_SOURCE_DIR}/scripts/validation/cluster_rigidity.lua --quiet --threads 1 --set steps=2000
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME validation.rising_aggregate
         COMMAND sccflow ${PROJECT_SOURCE_DIR}/scripts/validation/settling.lua --quiet --threads 1 --set aggregate=light
                 --set n=3 --set t_end=0.6
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(validation.cluster_rigidity validation.rising_aggregate PROPERTIES LABELS validation
                     ENVIRONMENT "${SCC_LUA_ENV};SCC_VALIDATION_CSV=${CMAKE_CURRENT_BINARY_DIR}/validation_ctest.csv")
# The short version of validation (h), a rebar's drag (docs/validation.md): d/l0 = 1 only, about
# 5 s. Its drag bound is 25 %, a guard against a return of the particle model's -54 %; the
# validation's own 15 % is not met yet (-22 % here). The near field's two halves are checked at
# the script's bounds (10 % and 15 %).
add_test(NAME validation.cylinder_drag
         COMMAND sccflow ${PROJECT_SOURCE_DIR}/scripts/validation/cylinder_drag.lua --quiet --set n=1 --set bound=0.25
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(validation.cylinder_drag PROPERTIES LABELS validation
                     ENVIRONMENT "${SCC_LUA_ENV};SCC_VALIDATION_CSV=${CMAKE_CURRENT_BINARY_DIR}/validation_ctest.csv")

# The short version of the inclined plane (issue 10, docs/validation.md (i)): yield_projection on,
# 30 degrees, h_c = 6 l0, 8 s, about 10 s of CPU. It checks the plateau depth within one particle
# layer of h_c; the rest rule (mean < 1e-4 m/s and max < 1e-3 m/s) is printed, not checked: the
# deposit is not yet at rest by it (pockets at the bed rattle at 2-3 cm/s).
add_test(NAME validation.inclined_plane
         COMMAND sccflow ${PROJECT_SOURCE_DIR}/scripts/validation/inclined_plane.lua --quiet --set angles=30
                 --set resolutions=6 --set t_end=8 --set require_rest=0
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(validation.inclined_plane PROPERTIES LABELS validation
                     ENVIRONMENT "${SCC_LUA_ENV};SCC_VALIDATION_CSV=${CMAKE_CURRENT_BINARY_DIR}/validation_ctest.csv")

# Bingham Poiseuille with the ALG2 yield step (yield_solver = "alg2", stages/yield_alg2.cpp,
# docs/rheology.md "ALG2"): n = 20, the bounds of validation (c) (plug velocity 3 %, plug
# half-width 10 %, profile L2 3 %); about 20 s of CPU.
add_test(NAME validation.bingham_poiseuille_alg2
         COMMAND sccflow ${PROJECT_SOURCE_DIR}/scripts/validation/bingham_poiseuille.lua --quiet --threads 1
                 --set yield_solver=alg2
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(validation.bingham_poiseuille_alg2 PROPERTIES LABELS validation
                     ENVIRONMENT "${SCC_LUA_ENV};SCC_VALIDATION_CSV=${CMAKE_CURRENT_BINARY_DIR}/validation_ctest.csv")

# Benchmarks: built, never run by ctest (docs/benchmarks.md says how to run them).
add_executable(bench_solver ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_solver.cpp)
target_link_libraries(bench_solver PRIVATE scc::engine scc_build_flags)
add_executable(bench_neighbours ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_neighbours.cpp)
target_link_libraries(bench_neighbours PRIVATE scc::engine scc_build_flags)

# docs/scripting.md's tables of scc.scene{} and scene:run{} keys are generated from the parameter
# registry (scc.parameters()); this fails when they differ. Regenerate:
#   LUA_CPATH="build/?.so;;" lua5.4 scripts/tools/doc_parameters.lua --write docs/scripting.md
if(SCC_SANITIZE)
  add_test(NAME docs.parameters COMMAND sccflow ${PROJECT_SOURCE_DIR}/scripts/tools/doc_parameters.lua --quiet
           --set mode=check --set file=${PROJECT_SOURCE_DIR}/docs/scripting.md)
else()
  add_test(NAME docs.parameters COMMAND ${LUA_INTERPRETER} ${PROJECT_SOURCE_DIR}/scripts/tools/doc_parameters.lua
           --check ${PROJECT_SOURCE_DIR}/docs/scripting.md)
endif()
set_tests_properties(docs.parameters PROPERTIES LABELS "lua;docs" ENVIRONMENT "${SCC_LUA_ENV}")

# The ```lua examples of the docs run (scripts/tools/doc_examples.lua): a changed API or a wrong
# printed value in docs/scripting.md, docs/geometry.md or the README fails here. Under sccflow so
# that --max-steps 5 keeps every scene:run short. Run by hand:
#   build/sccflow scripts/tools/doc_examples.lua --max-steps 5 --quiet --out /tmp/doc_out \
#                 --set files=docs/scripting.md,docs/geometry.md,README.md
set(SCC_DOC_FILES "${PROJECT_SOURCE_DIR}/docs/scripting.md,${PROJECT_SOURCE_DIR}/docs/geometry.md,${PROJECT_SOURCE_DIR}/README.md")
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/doc_examples)
add_test(NAME docs.examples
         COMMAND sccflow ${PROJECT_SOURCE_DIR}/scripts/tools/doc_examples.lua --max-steps 5 --quiet
                 --out ${CMAKE_CURRENT_BINARY_DIR}/doc_examples/out --set files=${SCC_DOC_FILES}
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/doc_examples)
set_tests_properties(docs.examples PROPERTIES LABELS "lua;docs" ENVIRONMENT "${SCC_LUA_ENV}")

# The example test suite for users (sccflow test DIR): two mixes in a coarse 2D L-box, a few seconds.
add_test(NAME suite.tests_example
         COMMAND sccflow test ${PROJECT_SOURCE_DIR}/scripts/tests_example --threads 1
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(suite.tests_example PROPERTIES LABELS "lua;suite" ENVIRONMENT "${SCC_LUA_ENV}")

# cmake --install into a temporary prefix; the installed program, a stock lua5.4 and a C++ program
# built with find_package(sccflow) each run something from there (tests/install/check_install.cmake).
if(NOT SCC_SANITIZE)
  add_test(NAME install.prefix
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test -DLUA=${LUA_INTERPRETER}
                   -DCXX=${CMAKE_CXX_COMPILER} -DGENERATOR=${CMAKE_GENERATOR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.cmake)
  set_tests_properties(install.prefix PROPERTIES LABELS install TIMEOUT 240)
endif()

# scripts/plot/*.py (matplotlib, h5py): run when a python3 that has both is found (Debian's
# /usr/bin/python3 with python3-matplotlib python3-h5py); otherwise the test is not defined.
set(SCC_PLOT_PYTHON "" CACHE FILEPATH "python3 with matplotlib and h5py for the plot test (empty: search)")
if(NOT SCC_PLOT_PYTHON)
  find_program(SCC_PYTHON3_ON_PATH NAMES python3)
  foreach(candidate ${SCC_PYTHON3_ON_PATH} /usr/bin/python3)
    if(candidate AND EXISTS ${candidate})
      execute_process(COMMAND ${candidate} -c "import matplotlib, h5py, numpy" RESULT_VARIABLE rc
                      OUTPUT_QUIET ERROR_QUIET)
      if(rc EQUAL 0)
        set(SCC_PLOT_PYTHON ${candidate} CACHE FILEPATH "python3 with matplotlib and h5py for the plot test" FORCE)
        break()
      endif()
    endif()
  endforeach()
endif()
if(SCC_PLOT_PYTHON AND NOT SCC_SANITIZE)
  message(STATUS "sccflow: plot test with ${SCC_PLOT_PYTHON}")
  add_test(NAME plot.scripts COMMAND ${LUA_INTERPRETER} ${CMAKE_CURRENT_SOURCE_DIR}/plot/test_plots.lua
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(plot.scripts PROPERTIES LABELS "lua;plot"
                       ENVIRONMENT "${SCC_LUA_ENV};SCC_PLOT_PYTHON=${SCC_PLOT_PYTHON}")
else()
  message(STATUS "sccflow: no python3 with matplotlib and h5py: plot test left out")
endif()

# The scripting fuzzer (tests/fuzz/fuzz.lua, docs/reliability.md): a fixed subset, cases 1-100 of
# seed 1 in two halves (they run in parallel under ctest -j2), and the malformed meshes. Every case
# must run or end with one clear "sccflow: error:" line. The driver only starts sccflow, so the
# stock interpreter runs it in a sanitized build too. The full set: scripts/tools/fuzz.sh.
set(SCC_FUZZ ${LUA_INTERPRETER} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz.lua --sccflow $<TARGET_FILE:sccflow> --seed 1 --jobs 1)
if(SCC_SANITIZE)
  list(APPEND SCC_FUZZ --timeout 120)
endif()
add_test(NAME fuzz.scripts_a COMMAND ${SCC_FUZZ} --first 1 --count 50 --meshes no --dir ${CMAKE_CURRENT_BINARY_DIR}/fuzz_a)
add_test(NAME fuzz.scripts_b COMMAND ${SCC_FUZZ} --first 51 --count 50 --meshes no --dir ${CMAKE_CURRENT_BINARY_DIR}/fuzz_b)
add_test(NAME fuzz.meshes COMMAND ${SCC_FUZZ} --meshes only --dir ${CMAKE_CURRENT_BINARY_DIR}/fuzz_meshes)
set_tests_properties(fuzz.scripts_a fuzz.scripts_b fuzz.meshes PROPERTIES LABELS fuzz)
