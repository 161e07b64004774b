add_executable(semshade main.cpp DevicesCommand.cpp RenderCommand.cpp BenchCommand.cpp BenchPassesCommand.cpp BenchAccuracyCommand.cpp PresetCommand.cpp InfoCommand.cpp ClutterCommand.cpp CliUtil.cpp)
target_link_libraries(semshade PRIVATE semshade_core CLI11::CLI11)
target_compile_definitions(semshade PRIVATE SEMSHADE_PRESET_DIR="${CMAKE_SOURCE_DIR}/presets")
