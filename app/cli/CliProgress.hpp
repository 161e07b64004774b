// --quiet and the one progress sink of a semshade run (core/io/Progress.hpp): quiet with
// --quiet, a line redrawn in place when stderr is a terminal, plain lines otherwise.
#pragma once

#include "io/Progress.hpp"
#include "scene/Scene.hpp"
#include "scene/StructureSelections.hpp"

#include <CLI/CLI.hpp>
#include <string>

namespace semshade::cli {

/// Adds -q/--quiet to a subcommand that runs long steps.
void addQuietOption(CLI::App& cmd);
/// Whether --quiet was given.
bool quiet();
/// The sink the commands hand to the core (cl::Context::setProgress, loadScene, ...), made on
/// first use. SEMSHADE_PROGRESS_MIN_SECONDS replaces the 1 s under which a step prints nothing
/// (0 shows every step; the CLI tests use it, as timings are no test's business).
ProgressSink& progress();

/// loadScene with progress(), then each of the scene's warnings (a recipe packed with
/// ?partial=1 that placed fewer than it asked) as a "semshade: warning: ..." line on stderr,
/// --quiet or not: a warning is a result, not progress.
Scene loadSceneReporting(const std::string& spec, const std::vector<StructureSelection>& selections = {});

} // namespace semshade::cli
