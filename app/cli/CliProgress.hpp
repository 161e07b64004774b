// --quiet and the one progress sink of a semshade run (core/io/Progress.hpp): quiet with
// --quiet, a line redrawn in place when stderr is a terminal, plain lines otherwise.
#pragma once

#include "io/Progress.hpp"

#include <CLI/CLI.hpp>

namespace semshade::cli {

/// Adds -q/--quiet to a subcommand that runs long steps.
void addQuietOption(CLI::App& cmd);
/// Whether --quiet was given.
bool quiet();
/// The sink the commands hand to the core (cl::Context::setProgress, loadScene, ...), made on
/// first use. SEMSHADE_PROGRESS_MIN_SECONDS replaces the 1 s under which a step prints nothing
/// (0 shows every step; the CLI tests use it, as timings are no test's business).
ProgressSink& progress();

} // namespace semshade::cli
