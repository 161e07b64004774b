// Writing one file so that nothing is ever half-written: write a temporary file next to the
// target, flush and fsync it, then rename it over the target. A failure or SIGINT/SIGTERM
// leaves the old file and no temporary (OutputSet.hpp: this is a set of one output; commands
// with several outputs stage them all in one OutputSet instead).
#pragma once

#include "io/TemporaryFiles.hpp"

#include <filesystem>
#include <string>

namespace semshade::io {

void writeFileAtomically(const std::filesystem::path& target, const void* data, size_t bytes);
void writeFileAtomically(const std::filesystem::path& target, const std::string& text);

/// Throws std::runtime_error("<path>: directory does not exist / is not writable / is a
/// directory") early, before any rendering work is spent.
void checkWritableTarget(const std::filesystem::path& target);

} // namespace semshade::io
