// Where compiled kernels are cached, so that the build's warm-kernels step, setup.sh's render
// and a user's later `build/bin/semshade render` in a plain shell all find the same binaries.
//
// Two caches matter on PoCL: semshade's program binaries (ProgramCache), and PoCL's own, where
// it compiles each kernel once more per work-group size (and grid class) at its first launch.
// A binary that runs from its build tree (<build>/bin/NAME beside <build>/CMakeCache.txt)
// keeps both in that tree: <build>/kernel-cache and <build>/pocl-cache, so a rebuilt checkout
// never sees another one's binaries. Elsewhere (an installed binary) semshade uses
// $XDG_CACHE_HOME/semshade, else ~/.cache/semshade, and PoCL its default. The environment
// always wins: SEMSHADE_CACHE_DIR, POCL_CACHE_DIR.
#pragma once

#include <filesystem>

namespace semshade::cl {

/// <build> when this executable is <build>/bin/NAME and <build>/CMakeCache.txt exists; else empty.
std::filesystem::path buildTreeOfExecutable();

/// $SEMSHADE_CACHE_DIR, else <build>/kernel-cache, else $XDG_CACHE_HOME/semshade, else
/// ~/.cache/semshade; empty when none applies (no disk cache).
std::filesystem::path defaultProgramCacheDirectory();

/// For a binary in its build tree, sets POCL_CACHE_DIR to <build>/pocl-cache unless the
/// environment names one. PoCL reads it once, when the first OpenCL call loads the platform,
/// so listDevices() calls this before anything else. Idempotent.
void preparePoclCacheDirectory();

} // namespace semshade::cl
