// semshade: the command-line front end. This is the one boundary where exceptions become
// one-line messages and a non-zero exit status.
#include "Commands.hpp"

#include <cstdio>
#include <exception>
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
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    try {
        for (auto& [cmd, action] : actions)
            if (cmd->parsed()) return action();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "semshade: error: %s\n", e.what());
        return 1;
    }
    return 1;
}
