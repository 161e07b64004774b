// The standard preset folders and shorthands over PresetSearchPath::standard() (the one search
// path, workspace/PresetSearchPath.hpp), used by the CLI, the studio and the benches alike: user
// presets ($XDG_DATA_HOME/semshade/presets) first, then the shipped ones (share/semshade/presets
// next to the executable).
#pragma once

#include "workspace/PresetSearchPath.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace semshade {

/// The installed or staged presets folder (share/semshade/presets beside the executable).
std::filesystem::path shippedPresetDir();
/// A shipped preset by name, ignoring user presets (the benches' fixed stages): may not exist.
std::filesystem::path shippedPresetPath(const std::string& name);
/// Where the studio's "Save as" puts presets given by bare name; may not exist yet.
std::filesystem::path userPresetDir();
/// Every preset on the search path, user presets first, each group sorted by name.
std::vector<PresetEntry> listPresets();
/// An existing file, or the name of a user or shipped preset ("ssao-baseline", with or
/// without ".json"). Throws std::invalid_argument: "no such file or preset 'x' (did you mean
/// 'y'?; see 'semshade preset list')".
std::filesystem::path resolvePreset(const std::string& nameOrPath);
/// True when `path` lies in the shipped presets folder or in the source tree's presets/
/// (which the studio never writes: saving there would change what every user starts from).
bool isShippedPreset(const std::filesystem::path& path);
/// Where a user copy of a preset called `name` goes: userPresetDir()/name.json.
std::filesystem::path userPresetPath(const std::string& name);

} // namespace semshade
