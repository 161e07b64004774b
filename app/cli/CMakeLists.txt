# The semshade executable: main.cpp on the library of subcommands (one file each, and the
# command line they make, CommandLine.hpp), which the tests and the argument-parser fuzz target
# (tests/fuzz/) link too, linked against semshade_core.
set(SEMSHADE_CLI_SOURCES CommandLine.cpp DevicesCommand.cpp RenderCommand.cpp BenchCommand.cpp BenchPassesCommand.cpp
  BenchAccuracyCommand.cpp AccuracyReference.cpp BenchLodCommand.cpp PresetCommand.cpp InfoCommand.cpp ClutterCommand.cpp ExperimentCommand.cpp
  CliUtil.cpp CliProgress.cpp WarmKernelsCommand.cpp BenchMotionCommand.cpp ZoomStages.cpp ManPage.cpp)
list(TRANSFORM SEMSHADE_CLI_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
add_library(semshade_cli STATIC ${SEMSHADE_CLI_SOURCES})
target_include_directories(semshade_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(semshade_cli PUBLIC semshade_core CLI11::CLI11)
add_executable(semshade main.cpp)
target_link_libraries(semshade PRIVATE semshade_cli)
# experiment clutter-zoom runs app/cli/plot_clutter_zoom.py with Debian's python3 (matplotlib).
find_program(SEMSHADE_DEBIAN_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SEMSHADE_DEBIAN_PYTHON3)
  set(SEMSHADE_DEBIAN_PYTHON3 python3)
endif()
target_compile_definitions(semshade_cli PRIVATE SEMSHADE_PYTHON3="${SEMSHADE_DEBIAN_PYTHON3}")
install(TARGETS semshade RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# semshade(1), generated from the CLI's own option tree (semshade manpage) whenever it is rebuilt.
set(SEMSHADE_MANPAGE ${CMAKE_BINARY_DIR}/share/man/man1/semshade.1)
add_custom_command(
  OUTPUT ${SEMSHADE_MANPAGE}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/share/man/man1
  COMMAND sh -c "\"$1\" manpage > \"$2.tmp\" && mv \"$2.tmp\" \"$2\"" sh $<TARGET_FILE:semshade> ${SEMSHADE_MANPAGE}
  DEPENDS semshade
  COMMENT "Generating semshade(1)"
  VERBATIM)
add_custom_target(semshade_manpage ALL DEPENDS ${SEMSHADE_MANPAGE})
install(FILES ${SEMSHADE_MANPAGE} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)

# Warm the kernel caches as a build step, so the first render is not the one that compiles
# them (README, "Two commands on a fresh Debian 12 machine"): the freshly linked semshade compiles and launches every kernel
# into <build>/kernel-cache and <build>/pocl-cache, where binaries in this build tree look
# (core/cl/CacheLocation.hpp). Again whenever a kernel source changes. Without an OpenCL
# device it only warns.
option(SEMSHADE_WARM_KERNELS "Compile and cache every kernel after building semshade" ON)
if(SEMSHADE_WARM_KERNELS)
  file(GLOB SEMSHADE_WARM_KERNEL_SOURCES CONFIGURE_DEPENDS
       ${CMAKE_SOURCE_DIR}/kernels/*.cl ${CMAKE_SOURCE_DIR}/kernels/shared/*.h)
  set(SEMSHADE_WARM_STAMP ${CMAKE_CURRENT_BINARY_DIR}/warm-kernels.stamp)
  add_custom_command(
    OUTPUT ${SEMSHADE_WARM_STAMP}
    COMMAND ${CMAKE_COMMAND} -DSEMSHADE=$<TARGET_FILE:semshade> -DSTAMP=${SEMSHADE_WARM_STAMP}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/WarmKernels.cmake
    DEPENDS ${SEMSHADE_WARM_KERNEL_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/WarmKernels.cmake
    COMMENT "Warming the kernel caches (semshade warm-kernels)"
    VERBATIM)
  add_custom_target(semshade_warm_kernels ALL DEPENDS ${SEMSHADE_WARM_STAMP})
  add_dependencies(semshade_warm_kernels semshade)
endif()
