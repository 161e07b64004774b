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

/// Throws std::invalid_argument("<what> <path>: ...") when the file does not exist, is not a
/// regular file (saying what it is: a FIFO, a directory, a device, a symbolic link loop) or is
/// larger than maxBytes; else returns its size. For readers that open the file themselves.
uint64_t checkInputFile(const std::filesystem::path& path, const std::string& what, uint64_t maxBytes);

/// The whole file, after checkInputFile; throws the same way when it cannot be read.
std::string readInputFile(const std::filesystem::path& path, const std::string& what, uint64_t maxBytes);

/// readInputFile, inflated when the file is gzip data (by its magic bytes, not its name):
/// at most maxInflated bytes of output, and a corrupt or truncated stream is an error naming
/// the file and the offset, never a shorter text.
std::string readMaybeGzippedInputFile(const std::filesystem::path& path, const std::string& what,
                                      uint64_t maxBytes, uint64_t maxInflated);

/// Throws std::invalid_argument("<source>: <json path>: nested deeper than 64 levels") when
/// `text` (JSON) nests arrays/objects deeper than kMaxJsonDepth; a linear scan, so it runs
/// before any recursive parser or printer sees the text.
void checkJsonDepth(const std::string& text, const std::string& source);

/// `text` for a message: control characters escaped, cut to `limit` characters with "...".
std::string quoteForMessage(const std::string& text, size_t limit = 80);

} // namespace semshade::io
