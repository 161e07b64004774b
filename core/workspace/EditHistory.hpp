// Undo/redo of every settings edit (parameters, thresholds, region flags, loads). Each entry
// holds the settings before and after; a continuous gesture (a slider drag, a paint stroke)
// merges into one entry while its merge key stays the same and endGesture() is not called.
#pragma once

#include "preset/Settings.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace semshade {

class EditHistory {
  public:
    explicit EditHistory(size_t limit = 1000) : limit_(limit) {}

    /// Records an edit. With a non-empty `mergeKey` equal to the last entry's, inside the same
    /// gesture, the last entry is extended instead (its "before" stays). Clears the redo list.
    /// An edit that changes nothing (identical preset text) is not recorded.
    void record(const std::string& label, const Settings& before, const Settings& after,
                const std::string& mergeKey = {});
    /// Ends the current gesture: the next edit starts a new entry even with the same key.
    void endGesture() { merging_ = false; }

    bool canUndo() const { return cursor_ > 0; }
    bool canRedo() const { return cursor_ < entries_.size(); }
    /// Label of the edit undo() / redo() would revert / re-apply ("" when none).
    std::string undoLabel() const { return canUndo() ? entries_[cursor_ - 1].label : std::string(); }
    std::string redoLabel() const { return canRedo() ? entries_[cursor_].label : std::string(); }

    /// The settings to apply, or nothing when there is nothing to undo / redo.
    std::optional<Settings> undo();
    std::optional<Settings> redo();

    void clear();
    size_t size() const { return entries_.size(); }
    size_t position() const { return cursor_; }

  private:
    struct Entry {
        std::string label, mergeKey;
        Settings before, after;
    };
    size_t limit_;
    std::vector<Entry> entries_;
    size_t cursor_ = 0; ///< entries_[0, cursor_) are applied
    bool merging_ = false;
};

} // namespace semshade
