#include "CommandLine.hpp"

#include "CliUtil.hpp"
#include "io/OneLine.hpp"

namespace semshade::cli {

std::unique_ptr<CommandLine> makeCommandLine() {
    auto cl = std::make_unique<CommandLine>();
    CLI::App& app = cl->app;
    app.require_subcommand(1);
    app.set_version_flag("--version", kSoftwareVersion);
    const auto add = [&](Action a) {
        cl->actions.emplace_back(app.get_subcommands({}).back(), std::move(a));
    };
    add(addDevicesCommand(app));
    add(addRenderCommand(app));
    add(addBenchCommand(app));
    add(addInfoCommand(app));
    add(addExportSceneCommand(app));
    add(addPresetCommand(app));
    add(addClutterCommand(app));
    add(addExperimentCommand(app));
    add(addManPageCommand(app));
    add(addWarmKernelsCommand(app));
    nameTextTypes(app);
    return cl;
}

std::string usageErrorLine(const CLI::App& app, const CLI::ParseError& error) {
    // Usage errors: one line naming the command, like every other error.
    const CLI::App* deepest = &app;
    std::string command = "semshade";
    while (!deepest->get_subcommands().empty()) {
        deepest = deepest->get_subcommands().front();
        command += " " + deepest->get_name();
    }
    return "semshade: error: " + io::oneLine(usageMessage(*deepest, error)) + " (see '" + command +
           " --help')";
}

} // namespace semshade::cli
