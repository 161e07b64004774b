# The semshade executable: main.cpp plus one file per subcommand, linked against semshade_core.
add_executable(semshade main.cpp DevicesCommand.cpp RenderCommand.cpp BenchCommand.cpp BenchPassesCommand.cpp BenchAccuracyCommand.cpp BenchLodCommand.cpp
  PresetCommand.cpp InfoCommand.cpp ClutterCommand.cpp ExperimentCommand.cpp CliUtil.cpp
  BenchMotionCommand.cpp ZoomStages.cpp ManPage.cpp)
target_link_libraries(semshade PRIVATE semshade_core CLI11::CLI11)
# experiment clutter-zoom runs app/cli/plot_clutter_zoom.py with Debian's python3 (matplotlib).
find_program(SEMSHADE_DEBIAN_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SEMSHADE_DEBIAN_PYTHON3)
  set(SEMSHADE_DEBIAN_PYTHON3 python3)
endif()
target_compile_definitions(semshade PRIVATE SEMSHADE_PYTHON3="${SEMSHADE_DEBIAN_PYTHON3}")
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
