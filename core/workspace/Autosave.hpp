// Crash recovery for the settings document: while it has unsaved changes, its preset text is
// written (atomically: temporary file, fsync, rename) to a recovery file at most once per
// interval; once it is clean again the file goes. A session that ends cleanly discards it, so
// only a crash leaves one behind for the next session to offer. Time is passed in (seconds on
// any monotonic clock), so the policy is testable without waiting.
#pragma once

#include "workspace/SettingsDocument.hpp"

#include <filesystem>
#include <limits>
#include <optional>
#include <string>

namespace semshade {

class Autosave {
  public:
    static constexpr double kDefaultInterval = 5.0;
    explicit Autosave(std::filesystem::path file, double intervalSeconds = kDefaultInterval)
        : file_(std::move(file)), interval_(intervalSeconds) {}

    const std::filesystem::path& file() const { return file_; }
    /// Whether tick() has anything to do: changes not yet written, or a file to remove.
    bool pending(const SettingsDocument& doc) const;
    /// When tick() next acts (+infinity when nothing is pending).
    double nextDue(const SettingsDocument& doc) const;
    /// At most once per interval: writes the document when dirty and changed since the last
    /// write, removes the file when the document is clean. Throws on write errors (the old
    /// file, if any, stays whole).
    void tick(const SettingsDocument& doc, double now);
    /// Removes the file (a save, a clean exit) and forgets what was written.
    void discard();
    /// The text of a recovery file left by an earlier session (nullopt when none).
    std::optional<std::string> leftover() const;

  private:
    std::filesystem::path file_;
    double interval_;
    double last_ = -std::numeric_limits<double>::infinity();
    std::string writtenJson_; ///< what the file holds now ("" when none was written)
};

} // namespace semshade
