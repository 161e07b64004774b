// semshade: the command-line front end. This is the one boundary where exceptions become
// one-line messages and a non-zero exit status: 2 for usage errors (unknown or malformed
// flags and commands, bad flag values), 1 for everything that fails at run time.
#include "CliUtil.hpp"
#include "Commands.hpp"
#include "io/DidYouMean.hpp"
#include "io/OneLine.hpp"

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
    add(semshade::cli::addManPageCommand(app));
    add(semshade::cli::addWarmKernelsCommand(app));
    semshade::cli::nameTextTypes(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // --help and --version are "errors" with exit code 0: let CLI11 print them.
        if (e.get_exit_code() == 0) return app.exit(e);
        // Usage errors: one line naming the command, like every other error.
        const CLI::App* deepest = &app;
        std::string command = "semshade";
        while (!deepest->get_subcommands().empty()) {
            deepest = deepest->get_subcommands().front();
            command += " " + deepest->get_name();
        }
        std::fprintf(stderr, "semshade: error: %s (see '%s --help')\n",
                     semshade::io::oneLine(semshade::cli::usageMessage(*deepest, e)).c_str(), command.c_str());
        return 2;
    }
    try {
        for (auto& [cmd, action] : actions)
            if (cmd->parsed()) return action();
    } catch (const semshade::cli::UsageError& e) {
        // oneLine: the last guard of "one line, no terminal control, valid UTF-8" for messages
        // that quote user input or a library's text.
        std::fprintf(stderr, "semshade: error: %s\n", semshade::io::oneLine(e.what()).c_str());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "semshade: error: %s\n", semshade::io::oneLine(e.what()).c_str());
        return 1;
    } catch (...) {
        std::fprintf(stderr, "semshade: error: unknown exception\n");
        return 1;
    }
    return 1;
}
