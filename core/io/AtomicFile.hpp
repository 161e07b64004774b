// Writing files so that nothing is ever half-written: write a temporary file next to the
// target, flush and fsync it, then rename it over the target. A failure leaves the old file.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace semshade::io {

/// Temporary name in the same directory as `target` (same filesystem, so rename is atomic);
/// keeps the extension so extension-driven writers (OIIO) pick the right format.
std::filesystem::path temporarySibling(const std::filesystem::path& target);

void writeFileAtomically(const std::filesystem::path& target, const void* data, size_t bytes);
void writeFileAtomically(const std::filesystem::path& target, const std::string& text);

/// Calls `writer(tempPath)`, then fsyncs and renames it onto `target`; on any exception the
/// temporary file is removed and the exception rethrown.
void replaceFileAtomically(const std::filesystem::path& target,
                           const std::function<void(const std::filesystem::path&)>& writer);

/// Throws std::runtime_error("<path>: directory does not exist / is not writable") early,
/// before any rendering work is spent.
void checkWritableTarget(const std::filesystem::path& target);

} // namespace semshade::io
