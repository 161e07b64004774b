// Subcommands of the semshade CLI. Each registers its options on the CLI11 app and returns
// the function to run when it was chosen.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace semshade::cli {

/// The program and version, as --version prints it and written images record it.
inline constexpr const char* kSoftwareVersion = "semshade 0.1.0";

using Action = std::function<int()>;

Action addDevicesCommand(CLI::App& app);
Action addRenderCommand(CLI::App& app);
Action addBenchCommand(CLI::App& app);
Action addPresetCommand(CLI::App& app);
Action addInfoCommand(CLI::App& app);
Action addClutterCommand(CLI::App& app);
Action addExportSceneCommand(CLI::App& app);
Action addExperimentCommand(CLI::App& app);
/// `manpage` (hidden): semshade(1) in roff, from the option tree of `app` as registered so far.
Action addManPageCommand(CLI::App& app);
Action addWarmKernelsCommand(CLI::App& app);
/// `bench passes`, registered under the bench subcommand.
Action addPassesBenchCommand(CLI::App& bench);
/// `bench accuracy`, registered under the bench subcommand.
Action addAccuracyBenchCommand(CLI::App& bench);
/// `bench lod`, registered under the bench subcommand.
Action addLodBenchCommand(CLI::App& bench);
/// `bench motion`, registered under the bench subcommand.
Action addMotionBenchCommand(CLI::App& bench);

} // namespace semshade::cli
