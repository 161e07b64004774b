// Reading what a user hands us, with limits: only regular files (a FIFO, a device or a
// directory is refused, never read forever), a size cap per kind of file, JSON nested at most
// kMaxJsonDepth deep (deeper input is refused with its JSON path before anything recurses over
// it), and values quoted in messages at most ~80 characters long, escaped.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

namespace semshade::io {

constexpr int kMaxJsonDepth = 64;

/// The whole file; throws std::invalid_argument("<what> <path>: ...") when it does not exist, is
/// not a regular file (saying what it is), is larger than maxBytes, or cannot be read.
std::string readInputFile(const std::filesystem::path& path, const std::string& what, uint64_t maxBytes);

/// Throws std::invalid_argument("<source>: <json path>: nested deeper than 64 levels") when
/// `text` (JSON) nests arrays/objects deeper than kMaxJsonDepth; a linear scan, so it runs
/// before any recursive parser or printer sees the text.
void checkJsonDepth(const std::string& text, const std::string& source);

/// `text` for a message: control characters escaped, cut to `limit` characters with "...".
std::string quoteForMessage(const std::string& text, size_t limit = 80);

} // namespace semshade::io
