// Small helpers shared by the CLI subcommands.
#pragma once

#include "preset/Settings.hpp"

#include <CLI/CLI.hpp>
#include <filesystem>
#include <glm/glm.hpp>
#include <map>
#include <string>

namespace semshade::cli {

/// Parses "x,y,z" into a vector; throws std::invalid_argument naming the flag.
glm::dvec3 parseVec3(const std::string& flag, const std::string& text);

/// Adds --device to a subcommand (index or name substring; see `semshade devices`).
void addDeviceOption(CLI::App& cmd, std::string& spec);

/// --model N and --assembly N of render, info and export-scene: the flags of a structure
/// file's scene-spec parameters (file.cif?model=N&assembly=N), mapped onto that same code.
struct StructureFlags {
    int model = 1, assembly = 0;
    CLI::Option* modelOpt = nullptr;
    CLI::Option* assemblyOpt = nullptr;
};
void addStructureOptions(CLI::App& cmd, StructureFlags& flags);
/// The scene spec with the given flags appended as parameters; throws std::invalid_argument
/// naming the flag when the scene is no structure file, a value is out of range, or the spec
/// already sets the parameter to another value.
std::string withStructureFlags(const std::string& scene, const StructureFlags& flags);

/// The shading flags of render and bench passes: --preset, --quality, --shading and one flag
/// per parameter of the table, applied in that order onto the defaults.
struct SettingsFlags {
    std::string preset, quality, shading;
    std::map<std::string, std::string> params; ///< table name → text, from the generated flags
};
void addSettingsOptions(CLI::App& cmd, SettingsFlags& flags);
/// Defaults → preset → quality level → shading mode → individual parameter flags; throws
/// std::invalid_argument naming the flag.
Settings settingsFrom(const SettingsFlags& flags);
/// A preset argument is a path, or the name of a shipped preset ("ssao-baseline").
std::filesystem::path resolvePresetPath(const std::string& arg);

/// Peak resident host memory of this process so far, in bytes.
size_t peakHostBytes();

} // namespace semshade::cli
