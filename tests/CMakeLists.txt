include(GoogleTest)

# Tests find scenes and the heapflow binary through these definitions.
set(HF_TEST_DEFS
  HEAPFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HEAPFLOW_BINARY="$<TARGET_FILE:heapflow>")

# Every test runs on one OpenMP thread: ctest -j runs tests side by side, and
# two 2-thread runs sharing 2 cores spin in each other's barriers (measured: 8x
# slower). Tests that compare thread counts live in parallel_tests, which asks
# ctest for both cores (PROCESSORS 2) so nothing runs beside it.
#   heapflow_test(NAME PROCESSORS [BINARY] LIBS lib... SOURCES file...)
# links only LIBS (so the contact tests rebuild with hf_contact alone); with
# BINARY, tests/support and the heapflow binary too, which the test runs.
function(heapflow_test name processors)
  cmake_parse_arguments(T "BINARY" "" "LIBS;SOURCES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE HEAPFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(T_BINARY)
    target_sources(${name} PRIVATE support/TestSupport.cpp)
    target_compile_definitions(${name} PRIVATE HEAPFLOW_BINARY="$<TARGET_FILE:heapflow>")
    add_dependencies(${name} heapflow)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600 PROCESSORS ${processors} ENVIRONMENT OMP_NUM_THREADS=1)
endfunction()

heapflow_test(contact_tests 1 LIBS hf_contact
              SOURCES unit/RestitutionTest.cpp unit/RowTestTest.cpp unit/PairGatherTest.cpp
                      unit/NeighborListTest.cpp unit/CoreShareTest.cpp)
# The contact models' tests: every file in tests/contact, so that a new
# model's test needs no edit here (docs/adding-a-contact-model.md).
file(GLOB contact_model_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/contact/*.cpp)
heapflow_test(contact_model_tests 1 LIBS hf_app SOURCES ${contact_model_tests})
heapflow_test(analysis_tests 1 LIBS hf_analysis
              SOURCES analysis/GrowthFitTest.cpp analysis/WaveSpeedsTest.cpp
                      analysis/BootstrapTest.cpp)
heapflow_test(unit_tests 1 BINARY LIBS hf_app
              SOURCES unit/SceneReaderTest.cpp unit/HeapObserverTest.cpp
                      unit/EffectSelectionTest.cpp unit/CoarseGrainTest.cpp
                      unit/FieldObserverTest.cpp unit/TimeStepTest.cpp unit/VelocityVerletTest.cpp
                      unit/StepsTest.cpp unit/PileSurfaceTest.cpp)
heapflow_test(physics_tests 1 BINARY LIBS hf_app
              SOURCES physics/CollisionTest.cpp physics/SlideToRollTest.cpp
                      physics/ConservationTest.cpp physics/HistoryTest.cpp
                      physics/SettleBoxTest.cpp physics/RollingResistanceTest.cpp
                      physics/HopperTest.cpp physics/HardCaseTest.cpp physics/MovingWallTest.cpp
                      physics/MixedPrecisionTest.cpp)
heapflow_test(app_tests 1 BINARY LIBS hf_app
              SOURCES app/BadSceneTest.cpp app/CommandLineTest.cpp app/SteerTest.cpp
                      app/EnsembleTest.cpp app/VerdictTest.cpp app/ReproducePlanTest.cpp
                      app/RunLoopTest.cpp)
heapflow_test(io_tests 1 BINARY LIBS hf_app SOURCES io/RunFileTest.cpp io/CheckpointTest.cpp)
# Preloaded into heapflow by the fault-injection test: SIGKILL at the K-th pwrite.
add_library(kill_at_write SHARED support/KillAtWrite.cpp)
target_link_libraries(kill_at_write PRIVATE ${CMAKE_DL_LIBS})
# Outside the sanitizers: the test preloads it into any build of heapflow.
target_compile_options(kill_at_write PRIVATE -fno-sanitize=all)
target_link_options(kill_at_write PRIVATE -fno-sanitize=all)
target_compile_definitions(io_tests PRIVATE KILL_AT_WRITE_LIBRARY="$<TARGET_FILE:kill_at_write>")
add_dependencies(io_tests kill_at_write)
heapflow_test(parallel_tests 2 BINARY LIBS hf_app SOURCES parallel/ThreadCountTest.cpp)
if(HEAPFLOW_RENDER)
  # Sweeps render their figures: hf_app_render.
  heapflow_test(sweep_tests 2 BINARY LIBS hf_app_render SOURCES app/SweepTest.cpp)
  heapflow_render_executable(sweep_tests)
endif()

# Includes against the modules' direction fail to build (layering/).
add_subdirectory(layering)

# A Python test (Debian's python3 and its packages, installed by
# scripts/setup) run on the heapflow binary: NAME SCRIPT TIMEOUT ARGS...
function(heapflow_python_test name script timeout)
  add_test(NAME ${name} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/${script}
                                $<TARGET_FILE:heapflow> ${ARGN})
  set_tests_properties(${name} PROPERTIES TIMEOUT ${timeout} ENVIRONMENT OMP_NUM_THREADS=1)
endfunction()
set(HF_SCENES ${CMAKE_CURRENT_SOURCE_DIR}/scenes)

# run.h5 read back with h5py; run.xdmf frame by frame with meshio; fields.xdmf
# (the coarse-grained fields' index) against run.h5.
heapflow_python_test(RunFile.ReadableWithH5py io/read_run_h5.py 120
                     ${HF_SCENES}/good_channel.toml /tmp/hf_h5py_run)
heapflow_python_test(RunFile.ReadableWithMeshio io/read_run_meshio.py 120
                     ${HF_SCENES}/good_channel.toml /tmp/hf_meshio_run)
heapflow_python_test(RunFile.FieldsIndexMatches io/read_fields_xdmf.py 120
                     ${HF_SCENES}/channel_fields.toml /tmp/hf_fields_xdmf)

if(HEAPFLOW_RENDER)
# The reports open in headless Chromium (Debian's chromium), moved away from
# their folder: every figure decodes, the tables are there, the screenshot is
# not blank. The reproduce report is made from the committed study results.
heapflow_python_test(Report.DemoOpensInChromium app/report_in_chromium.py 300
                     demo ${HF_SCENES}/channel_fields.toml /tmp/hf_report_demo)
heapflow_python_test(Report.ReproduceOpensInChromium app/report_in_chromium.py 300
                     reproduce ${PROJECT_SOURCE_DIR}/docs/reproduction/full /tmp/hf_report_repro)

# Rendering (render/, VTK through OSMesa): its own main for --update-baselines.
add_executable(render_tests render/RenderTest.cpp)
target_link_libraries(render_tests PRIVATE hf_app_render GTest::gtest)
target_compile_definitions(render_tests PRIVATE ${HF_TEST_DEFS})
heapflow_render_executable(render_tests)
gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 120 ENVIRONMENT "OMP_NUM_THREADS=1;DISPLAY=")

# The front end under Xvfb (xvfb-run from Debian's xvfb): a script changes Q_in
# and W through the command layer, runs, analyses and compares a screenshot of
# the window with tests/ui/baselines/smoke.png. Update the baseline with
#   xvfb-run -a build/release/ui/heapflow-ui tests/scenes/good_channel.toml \
#     --size 800 --script tests/ui/smoke.script --update-baselines
if(HEAPFLOW_HAVE_UI)
  find_program(XVFB_RUN xvfb-run REQUIRED)
  # Under ASan: no leak check for the window's process. Mesa's X11 driver
  # under Xvfb keeps allocations till exit that LeakSanitizer can only place
  # at addresses of no loaded library, so no suppression names them.
  set(ui_env OMP_NUM_THREADS=1)
  if(HEAPFLOW_SANITIZE)
    list(APPEND ui_env ASAN_OPTIONS=detect_leaks=0)
  endif()
  # Each test gives xvfb-run its own X authority file (-f). Without one,
  # xvfb-run makes a temporary folder and, at exit, removes it before it
  # stops the X server, which may still write there: "problem while cleaning
  # up temporary directory", exit 5 instead of the program's (seen once in
  # 2 under ASan, session 22).
  set(xauth ${CMAKE_CURRENT_BINARY_DIR}/xauthority)
  add_test(NAME UI.SmokeUnderXvfb
           COMMAND ${XVFB_RUN} -a -f ${xauth}_smoke -s "-screen 0 1024x768x24"
                   $<TARGET_FILE:heapflow-ui> ${CMAKE_CURRENT_SOURCE_DIR}/scenes/good_channel.toml
                   --size 800 --threads 1 --script ${CMAKE_CURRENT_SOURCE_DIR}/ui/smoke.script
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(UI.SmokeUnderXvfb PROPERTIES TIMEOUT 300 ENVIRONMENT "${ui_env}")
  # Exit codes as README's table gives them, checked with the output
  # (tests/expect_exit.sh): 2 without a display and for a refused value, 1
  # for a screenshot unlike its baseline.
  set(expect_exit ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.sh)
  set(ui_window -s "-screen 0 1024x768x24" $<TARGET_FILE:heapflow-ui>
      ${CMAKE_CURRENT_SOURCE_DIR}/scenes/good_channel.toml --size 800 --threads 1)
  add_test(NAME UI.SaysSoWithoutADisplay
           COMMAND ${expect_exit} 2 "no display.*heapflow run, heapflow render"
                   $<TARGET_FILE:heapflow-ui>)
  set_tests_properties(UI.SaysSoWithoutADisplay PROPERTIES ENVIRONMENT "DISPLAY=;WAYLAND_DISPLAY=")
  add_test(NAME UI.ARefusedScriptValueIsExit2
           COMMAND ${expect_exit} 2 "refused.script:5: .*allowed 0 to 80"
                   ${XVFB_RUN} -a -f ${xauth}_refused ${ui_window}
                   --script ${CMAKE_CURRENT_SOURCE_DIR}/ui/refused.script)
  add_test(NAME UI.AScreenshotUnlikeItsBaselineIsExit1
           COMMAND ${expect_exit} 1 "error [0-9.]+ \\(tolerance 0.500\\)"
                   ${XVFB_RUN} -a -f ${xauth}_mismatch ${ui_window}
                   --script ${CMAKE_CURRENT_SOURCE_DIR}/ui/mismatch.script
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(UI.ARefusedScriptValueIsExit2 UI.AScreenshotUnlikeItsBaselineIsExit1
                       PROPERTIES TIMEOUT 120 ENVIRONMENT "${ui_env}")
endif()
endif()

# The scene fuzzer (tests/fuzz/SceneFuzz.cpp): seeded mutations of every
# good and bad scene through the loader, the builder and 200 steps, each in a
# child; fails on an internal error, a signal or sanitizer report, or a hang.
# CI runs it under the asan preset too (scripts/test).
add_executable(scene_fuzz fuzz/SceneFuzz.cpp)
target_link_libraries(scene_fuzz PRIVATE hf_app)
set(HEAPFLOW_FUZZ_SECONDS 60 CACHE STRING "Budget of the Fuzz.Scenes test [s]")
add_test(NAME Fuzz.Scenes
         COMMAND scene_fuzz --seconds ${HEAPFLOW_FUZZ_SECONDS} --seed 1
                 --keep ${CMAKE_CURRENT_BINARY_DIR}/fuzz-failures ${PROJECT_SOURCE_DIR}/scenes
                 ${CMAKE_CURRENT_SOURCE_DIR}/scenes ${CMAKE_CURRENT_SOURCE_DIR}/scenes/bad
                 ${CMAKE_CURRENT_SOURCE_DIR}/scenes/hard)
math(EXPR fuzz_timeout "${HEAPFLOW_FUZZ_SECONDS} * 3 + 60")
set_tests_properties(Fuzz.Scenes PROPERTIES TIMEOUT ${fuzz_timeout} ENVIRONMENT OMP_NUM_THREADS=1)

# The run-file fuzzer (tests/fuzz/RunFileFuzz.cpp): seeded mutations of a
# short channel run's checkpoint.bin (behind a checksum made to match) and
# run.h5 (well-formed HDF5, wrong content), each given to `heapflow analyze`
# and a resume in a child; fails as Fuzz.Scenes does.
add_executable(run_file_fuzz fuzz/RunFileFuzz.cpp)
target_link_libraries(run_file_fuzz PRIVATE hf_app)
add_test(NAME Fuzz.RunFilesSeed
         COMMAND $<TARGET_FILE:heapflow> run ${CMAKE_CURRENT_SOURCE_DIR}/scenes/channel_fields.toml
                 --steps 3000 --set output.frames_every_s=0.01 --quiet --threads 1
                 --out ${CMAKE_CURRENT_BINARY_DIR}/fuzz-run-seed)
set_tests_properties(Fuzz.RunFilesSeed PROPERTIES FIXTURES_SETUP fuzz_run_seed)
add_test(NAME Fuzz.RunFiles
         COMMAND run_file_fuzz --seconds ${HEAPFLOW_FUZZ_SECONDS} --seed 1 --steps 3200
                 --keep ${CMAKE_CURRENT_BINARY_DIR}/fuzz-run-failures
                 ${CMAKE_CURRENT_BINARY_DIR}/fuzz-run-seed)
set_tests_properties(Fuzz.RunFiles PROPERTIES FIXTURES_REQUIRED fuzz_run_seed
                     TIMEOUT ${fuzz_timeout} ENVIRONMENT OMP_NUM_THREADS=1)

# Hard case, a dense pile of 10,000 grains at rest for 2e5 steps: four tests
# chained by fixtures (the pile pours for 1e5 steps; it settles; steps 0 to 1e5
# at rest; steps 1e5 to 2e5, judged over all 2e5), each on both cores and each
# under two minutes alone (timeouts of 400 s: over 3x the longest, 121 s).
add_executable(pile_tests physics/DensePileTest.cpp)
target_link_libraries(pile_tests PRIVATE hf_app GTest::gtest GTest::gtest_main)
target_compile_definitions(pile_tests PRIVATE ${HF_TEST_DEFS})
add_test(NAME HardCase.DensePilePours COMMAND pile_tests --gtest_filter=DensePile.Pours)
add_test(NAME HardCase.DensePileSettles COMMAND pile_tests --gtest_filter=DensePile.Settles)
add_test(NAME HardCase.DensePileAtRestSteps0To1e5
         COMMAND pile_tests --gtest_filter=DensePile.AtRestFirstHalf)
add_test(NAME HardCase.DensePileAtRestSteps1e5To2e5
         COMMAND pile_tests --gtest_filter=DensePile.AtRestSecondHalf)
set_tests_properties(HardCase.DensePilePours PROPERTIES FIXTURES_SETUP dense_pile_poured
                     PROCESSORS 2 TIMEOUT 400)
set_tests_properties(HardCase.DensePileSettles PROPERTIES FIXTURES_REQUIRED dense_pile_poured
                     FIXTURES_SETUP dense_pile PROCESSORS 2 TIMEOUT 400)
set_tests_properties(HardCase.DensePileAtRestSteps0To1e5 PROPERTIES
                     FIXTURES_REQUIRED "dense_pile_poured;dense_pile"
                     FIXTURES_SETUP dense_pile_half PROCESSORS 2 TIMEOUT 400)
set_tests_properties(HardCase.DensePileAtRestSteps1e5To2e5 PROPERTIES
                     FIXTURES_REQUIRED "dense_pile_poured;dense_pile;dense_pile_half"
                     PROCESSORS 2 TIMEOUT 400)
# The same 2e5 steps at rest from the settled pile with the pair law in float
# ([numerics] precision = "mixed", docs/precision.md).
add_test(NAME HardCase.DensePileMixedAtRestSteps0To1e5
         COMMAND pile_tests --gtest_filter=DensePile.MixedAtRestFirstHalf)
add_test(NAME HardCase.DensePileMixedAtRestSteps1e5To2e5
         COMMAND pile_tests --gtest_filter=DensePile.MixedAtRestSecondHalf)
set_tests_properties(HardCase.DensePileMixedAtRestSteps0To1e5 PROPERTIES
                     FIXTURES_REQUIRED "dense_pile_poured;dense_pile"
                     FIXTURES_SETUP dense_pile_half_mixed PROCESSORS 2 TIMEOUT 400)
set_tests_properties(HardCase.DensePileMixedAtRestSteps1e5To2e5 PROPERTIES
                     FIXTURES_REQUIRED "dense_pile_poured;dense_pile;dense_pile_half_mixed"
                     PROCESSORS 2 TIMEOUT 400)
