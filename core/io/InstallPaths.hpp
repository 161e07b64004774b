// Where a running semshade finds its data: relative to its own executable, so an installed
// copy (PREFIX/bin + PREFIX/share/semshade) and a build tree (build/bin + build/share/semshade,
// staged by CMake) work the same way, and no source-tree path is compiled in.
#pragma once

#include <filesystem>

namespace semshade {

/// Directory of the running executable (/proc/self/exe); the current directory if that fails.
std::filesystem::path executableDir();
/// EXE_DIR/../share/semshade: shipped presets (presets/) and scripts (scripts/).
std::filesystem::path dataDir();
/// $XDG_DATA_HOME/semshade, else ~/.local/share/semshade: the user's own files (presets/).
std::filesystem::path userDataDir();

} // namespace semshade
