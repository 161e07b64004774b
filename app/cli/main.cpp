// semshade: the command-line front end. This is the one boundary where exceptions become
// one-line messages and a non-zero exit status.
#include "Commands.hpp"

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

int main(int argc, char** argv) {
    CLI::App app{"semshade: semantic screen-space occlusion for multiscale molecular scenes"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "semshade 0.1.0");
    std::vector<std::pair<CLI::App*, semshade::cli::Action>> actions;
    const auto add = [&](semshade::cli::Action a) { actions.emplace_back(app.get_subcommands({}).back(), a); };
    add(semshade::cli::addDevicesCommand(app));
    add(semshade::cli::addRenderCommand(app));
    add(semshade::cli::addBenchCommand(app));
    add(semshade::cli::addInfoCommand(app));
    add(semshade::cli::addExportSceneCommand(app));
    add(semshade::cli::addPresetCommand(app));
    add(semshade::cli::addClutterCommand(app));
    add(semshade::cli::addExperimentCommand(app));
    add(semshade::cli::addWarmKernelsCommand(app));
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // --help and --version are "errors" with exit code 0: let CLI11 print them.
        if (e.get_exit_code() == 0) return app.exit(e);
        // Usage errors: one line naming the command, like every other error.
        std::string command = "semshade";
        for (const CLI::App* a = &app; a;) {
            const auto chosen = a->get_subcommands();
            a = chosen.empty() ? nullptr : chosen.front();
            if (a) command += " " + a->get_name();
        }
        std::string message = e.what();
        if (app.get_subcommands().empty() && !app.remaining().empty()) {
            std::string names;
            for (const CLI::App* sub : app.get_subcommands({})) names += (names.empty() ? "" : ", ") + sub->get_name();
            const std::string first = app.remaining().front();
            message = std::string(first.rfind('-', 0) == 0 ? "unknown option '" : "unknown command '") + first +
                      "' (commands: " + names + ")";
        }
        std::fprintf(stderr, "semshade: error: %s (see '%s --help')\n", message.c_str(), command.c_str());
        return 1;
    }
    try {
        for (auto& [cmd, action] : actions)
            if (cmd->parsed()) return action();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "semshade: error: %s\n", e.what());
        return 1;
    } catch (...) {
        std::fprintf(stderr, "semshade: error: unknown exception\n");
        return 1;
    }
    return 1;
}
