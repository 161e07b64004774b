// The semshade command line as main() parses it: every subcommand registered on one CLI11 app,
// and the one-line usage error main prints when parsing fails. Shared with the argument-parser
// fuzz target (tests/fuzz/), so what is fuzzed is the tree and the messages users get.
#pragma once

#include "Commands.hpp"

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace semshade::cli {

struct CommandLine {
    CLI::App app{"semshade: semantic screen-space occlusion for multiscale molecular scenes"};
    std::vector<std::pair<CLI::App*, Action>> actions; ///< the subcommand and what it runs when chosen
};

/// Every subcommand, its options and their validators; nothing runs until an action is called.
/// (CLI::App is neither copyable nor movable, hence the pointer.)
std::unique_ptr<CommandLine> makeCommandLine();

/// The line main prints on stderr for a parse error of `app` (exit status 2):
/// "semshade: error: <what> (see 'semshade <command> --help')", without the newline.
std::string usageErrorLine(const CLI::App& app, const CLI::ParseError& error);

} // namespace semshade::cli
