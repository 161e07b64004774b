find_package(GTest REQUIRED)
add_executable(semshade_tests
  test_main.cpp
  blur_test.cpp
  bounce_test.cpp
  cache_location_test.cpp
  color_test.cpp
  cli_options_test.cpp
  clutter_test.cpp
  gbuffer_test.cpp
  frame_graph_test.cpp
  levels_test.cpp
  lod_test.cpp
  pipeline_test.cpp
  occlusion_test.cpp
  outline_test.cpp
  output_set_test.cpp
  reference_test.cpp
  runtime_test.cpp
  scene_test.cpp
  schema_test.cpp
  shadow_test.cpp
  structure_test.cpp
  structure_levels_test.cpp
  fuzz_replay_test.cpp
  image_input_test.cpp
  input_limits_test.cpp
  fuzz/LoaderFuzz.cpp
  fuzz/FrontEndFuzz.cpp
  preset_library_test.cpp
  progress_test.cpp
  progressive_test.cpp
  antialias_test.cpp
  imaging_test.cpp
  visibility_test.cpp
  workspace_test.cpp)
target_link_libraries(semshade_tests PRIVATE semshade_cli GTest::gtest)
target_compile_definitions(semshade_tests PRIVATE SEMSHADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  SEMSHADE_BINARY_DIR="${CMAKE_BINARY_DIR}")
target_include_directories(semshade_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/support
  ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
# Kernel binaries cached inside the build tree, never in the user's home, so tests never
# see binaries from another checkout.
set(SEMSHADE_TEST_ENV "SEMSHADE_CACHE_DIR=${CMAKE_BINARY_DIR}/kernel-cache;POCL_CACHE_DIR=${CMAKE_BINARY_DIR}/pocl-cache")
include(GoogleTest)
gtest_discover_tests(semshade_tests PROPERTIES ENVIRONMENT "${SEMSHADE_TEST_ENV}" DISCOVERY_TIMEOUT 60)
add_test(NAME cli_runs COMMAND ${CMAKE_SOURCE_DIR}/tests/cli_runs.sh $<TARGET_FILE:semshade>)
set_tests_properties(cli_runs PROPERTIES ENVIRONMENT "${SEMSHADE_TEST_ENV}")
# The table of bad inputs (tests/bad_inputs/*.tsv): one row a command that must fail with one
# line naming the culprit, a given exit status, and no file written or changed.
add_test(NAME bad_inputs COMMAND ${CMAKE_SOURCE_DIR}/tests/bad_inputs/run.sh $<TARGET_FILE:semshade>)
set_tests_properties(bad_inputs PROPERTIES ENVIRONMENT "${SEMSHADE_TEST_ENV}" TIMEOUT 1200)
# All outputs or none: SIGTERM/SIGINT/SIGKILL during a big render's writes, stale temporaries,
# a destination turning into a directory, a write failing after the first output.
add_test(NAME output_kill COMMAND ${CMAKE_SOURCE_DIR}/tests/output_kill_test.sh $<TARGET_FILE:semshade>)
set_tests_properties(output_kill PROPERTIES ENVIRONMENT "${SEMSHADE_TEST_ENV}" TIMEOUT 900)
# cmake --install into a temporary prefix, then render, list presets and save a user preset
# from the studio with the source and build trees hidden (a private mount namespace).
add_test(NAME install COMMAND ${CMAKE_SOURCE_DIR}/tests/install_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(install PROPERTIES TIMEOUT 600)
# Progress lines: plain when stderr is no terminal, none with --quiet, final lines on a pty.
add_test(NAME cli_progress COMMAND ${CMAKE_SOURCE_DIR}/tests/cli_progress.sh $<TARGET_FILE:semshade> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_progress PROPERTIES ENVIRONMENT "${SEMSHADE_TEST_ENV}" TIMEOUT 600)

# Studio: the UI-free logic under GoogleTest; the executable under Xvfb (when it is built).
add_executable(semshade_studio_tests test_main.cpp studio_logic_test.cpp studio_worker_test.cpp)
target_link_libraries(semshade_studio_tests PRIVATE semshade_studio_logic GTest::gtest)
target_include_directories(semshade_studio_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gtest_discover_tests(semshade_studio_tests TEST_PREFIX "studio." PROPERTIES ENVIRONMENT "${SEMSHADE_TEST_ENV}"
  DISCOVERY_TIMEOUT 60)
find_program(SEMSHADE_XVFB_RUN xvfb-run)
if(TARGET semshade-studio AND SEMSHADE_XVFB_RUN)
  add_test(NAME studio_smoke COMMAND ${CMAKE_SOURCE_DIR}/tests/studio_smoke.sh $<TARGET_FILE:semshade-studio>)
  set_tests_properties(studio_smoke PROPERTIES ENVIRONMENT "${SEMSHADE_TEST_ENV}" TIMEOUT 600)
  # Real X events: paint a region in the viewport, Ctrl+S, check the saved preset and a screenshot.
  add_test(NAME studio_e2e COMMAND ${CMAKE_SOURCE_DIR}/tests/studio_e2e.sh $<TARGET_FILE:semshade-studio> ${CMAKE_SOURCE_DIR})
  set_tests_properties(studio_e2e PROPERTIES ENVIRONMENT "${SEMSHADE_TEST_ENV}" TIMEOUT 600)
  # Refinement converges and idles, visible flag, views, thumbnails, scene opening (real X events).
  add_test(NAME studio_features_e2e COMMAND ${CMAKE_SOURCE_DIR}/tests/studio_features_e2e.sh $<TARGET_FILE:semshade-studio> ${CMAKE_SOURCE_DIR})
  set_tests_properties(studio_features_e2e PROPERTIES ENVIRONMENT "${SEMSHADE_TEST_ENV}" TIMEOUT 600)
endif()

# libFuzzer targets of the loaders (clang only, off by default; README "Fuzzing").
option(SEMSHADE_FUZZ "Build the libFuzzer targets of the loaders (needs clang)" OFF)
if(SEMSHADE_FUZZ)
  add_subdirectory(fuzz)
endif()

# bench accuracy --quick on a tiny configuration: output format only, never timings.
add_test(NAME bench_accuracy_smoke COMMAND ${CMAKE_SOURCE_DIR}/tests/bench_accuracy_smoke.sh $<TARGET_FILE:semshade> ${CMAKE_SOURCE_DIR})
set_tests_properties(bench_accuracy_smoke PROPERTIES ENVIRONMENT "${SEMSHADE_TEST_ENV}" TIMEOUT 600)

# Feature Congestion against the independent numpy/scipy reference (tests/reference/): a
# semshade render, a photograph (python-matplotlib-data) and an RGBA splash (pymol-data), each
# a 320x240 crop: scalar and component means within 1%, every map pixel within 0.01%.
# Debian's python3 (numpy, scipy, PIL), not whatever python3 comes first on PATH.
find_program(SEMSHADE_DEBIAN_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SEMSHADE_DEBIAN_PYTHON3)
  set(SEMSHADE_DEBIAN_PYTHON3 python3)
endif()
add_test(NAME clutter_reference
  COMMAND ${SEMSHADE_DEBIAN_PYTHON3} ${CMAKE_SOURCE_DIR}/tests/reference/compare_clutter.py $<TARGET_FILE:semshade>
          --tolerance 0.01 --pixel-tolerance 1e-4
          ${CMAKE_SOURCE_DIR}/tests/data/readme/builtin-hiv.jpg@320x240+480+240
          /usr/share/matplotlib/mpl-data/sample_data/grace_hopper.jpg@320x240+96+120
          /usr/share/pymol/data/pymol/splash.png@320x240+160+120)
set_tests_properties(clutter_reference PROPERTIES ENVIRONMENT "${SEMSHADE_TEST_ENV}" TIMEOUT 300)

# experiment clutter-zoom at 96x54: files, CSV/Markdown format, sheet and plot, bad --size; no timings.
add_test(NAME clutter_zoom_smoke COMMAND ${CMAKE_SOURCE_DIR}/tests/clutter_zoom_smoke.sh $<TARGET_FILE:semshade>)
set_tests_properties(clutter_zoom_smoke PROPERTIES ENVIRONMENT "${SEMSHADE_TEST_ENV}" TIMEOUT 600)
