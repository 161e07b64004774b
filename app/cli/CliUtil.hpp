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

/// Peak resident host memory of this process so far, in bytes.
size_t peakHostBytes();

} // namespace semshade::cli
