cmake_minimum_required(VERSION 3.22)
project(semshade VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

add_compile_options(-Wall -Wextra -Wpedantic)
# CI builds (.ci/run) turn the project's own warnings into errors; off by default, so a newer
# compiler's new warning never stops a user's build. Headers of dependencies are included as
# system headers (-isystem, imported targets), whose warnings are not reported at all.
option(SEMSHADE_WERROR "Treat compiler warnings in semshade's own code as errors (CI)" OFF)
if(SEMSHADE_WERROR)
  add_compile_options(-Werror)
endif()
# Sanitizer builds of the unit tests (.ci/run, tests/sanitize.sh): "address,undefined" or
# "thread", compiled into every target and linked into every executable. UBSan is left
# recoverable at compile time (GCC's default) so that its suppression file is consulted;
# tests/sanitize.sh makes it abort on the first unsuppressed finding (UBSAN_OPTIONS
# halt_on_error=1), so a test run with one fails instead of printing and passing. ASan and TSan
# stop on their first report anyway.
set(SEMSHADE_SANITIZE "" CACHE STRING "Sanitizers to build with: address,undefined or thread (empty: none)")
if(SEMSHADE_SANITIZE)
  add_compile_options(-fsanitize=${SEMSHADE_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${SEMSHADE_SANITIZE})
endif()
# __FILE__ in diagnostics as a repository path ("core/cl/Context.cpp:42"): binaries carry no
# source-tree path, so nothing can depend on where the sources were built.
add_compile_options(-fmacro-prefix-map=${CMAKE_SOURCE_DIR}/=)
# GCC 12 reports a false -Wrestrict inside libstdc++ for std::string concatenation at -O2
# (GCC bug 105329); it is not about our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()

# Dependencies: Debian 12 packages only (see README, setup.sh).
find_package(OpenCL REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# oneTBB, the task system (core/task/TaskSystem.hpp); Debian's libtbb-dev ships its CMake config.
find_package(TBB REQUIRED)
include(third_party/OpenImageIO.cmake)

enable_testing()

# Data the executables find relative to themselves (EXE_DIR/../share/semshade): staged into the
# build tree at configure time, so build/bin/semshade and an installed PREFIX/bin/semshade look
# in the same relative place and nothing depends on where the sources were.
set(SEMSHADE_STAGED_DATA ${CMAKE_BINARY_DIR}/share/semshade)
file(GLOB SEMSHADE_PRESET_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/presets/*.json)
set(SEMSHADE_SCRIPT_FILES ${CMAKE_SOURCE_DIR}/app/cli/plot_clutter_zoom.py ${CMAKE_SOURCE_DIR}/tests/bench/pareto_plot.py)
file(REMOVE_RECURSE ${SEMSHADE_STAGED_DATA}/presets)
foreach(f ${SEMSHADE_PRESET_FILES})
  get_filename_component(n ${f} NAME)
  configure_file(${f} ${SEMSHADE_STAGED_DATA}/presets/${n} COPYONLY)
endforeach()
foreach(f ${SEMSHADE_SCRIPT_FILES})
  get_filename_component(n ${f} NAME)
  configure_file(${f} ${SEMSHADE_STAGED_DATA}/scripts/${n} COPYONLY)
endforeach()

include(GNUInstallDirs)
add_subdirectory(core)
add_subdirectory(app)
add_subdirectory(tests)

# cmake --install build --prefix P: P/bin/{semshade,semshade-studio}, P/share/semshade/{presets,
# scripts}, P/share/man/man1/semshade.1 (generated from the CLI's own help; see app/cli).
install(FILES ${SEMSHADE_PRESET_FILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/semshade/presets)
install(PROGRAMS ${SEMSHADE_SCRIPT_FILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/semshade/scripts)
