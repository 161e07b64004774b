// Small helpers shared by the CLI subcommands.
#pragma once

#include <glm/glm.hpp>

#include <CLI/CLI.hpp>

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

/// Peak resident host memory of this process so far, in bytes.
size_t peakHostBytes();

} // namespace semshade::cli
