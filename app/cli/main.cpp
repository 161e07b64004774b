// semshade: the command-line front end. This is the one boundary where exceptions become
// one-line messages and a non-zero exit status: 2 for usage errors (unknown or malformed
// flags and commands, bad flag values), 1 for everything that fails at run time.
#include "CliUtil.hpp"
#include "CommandLine.hpp"
#include "io/OneLine.hpp"

#include <cstdio>
#include <exception>
#include <string>

int main(int argc, char** argv) {
    const auto cl = semshade::cli::makeCommandLine();
    try {
        cl->app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // --help and --version are "errors" with exit code 0: let CLI11 print them.
        if (e.get_exit_code() == 0) return cl->app.exit(e);
        std::fprintf(stderr, "%s\n", semshade::cli::usageErrorLine(cl->app, e).c_str());
        return 2;
    }
    try {
        for (auto& [cmd, action] : cl->actions)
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
