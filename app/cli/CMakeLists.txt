add_executable(semshade main.cpp DevicesCommand.cpp RenderCommand.cpp BenchCommand.cpp BenchPassesCommand.cpp BenchAccuracyCommand.cpp BenchLodCommand.cpp
  PresetCommand.cpp InfoCommand.cpp ClutterCommand.cpp ExperimentCommand.cpp CliUtil.cpp CliProgress.cpp
  BenchMotionCommand.cpp ZoomStages.cpp)
target_link_libraries(semshade PRIVATE semshade_core CLI11::CLI11)
# experiment clutter-zoom runs app/cli/plot_clutter_zoom.py with Debian's python3 (matplotlib).
find_program(SEMSHADE_DEBIAN_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SEMSHADE_DEBIAN_PYTHON3)
  set(SEMSHADE_DEBIAN_PYTHON3 python3)
endif()
target_compile_definitions(semshade PRIVATE SEMSHADE_PRESET_DIR="${CMAKE_SOURCE_DIR}/presets"
  SEMSHADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}" SEMSHADE_PYTHON3="${SEMSHADE_DEBIAN_PYTHON3}")
