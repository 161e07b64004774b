// Undo/redo of settings edits (EditHistory.hpp), with continuous gestures merged into one entry.
#include "workspace/EditHistory.hpp"

#include "preset/Preset.hpp"

namespace semshade {

void EditHistory::record(const std::string& label, const Settings& before, const Settings& after,
                         const std::string& mergeKey) {
    const bool merge = merging_ && !mergeKey.empty() && cursor_ == entries_.size() && cursor_ > 0 &&
                       entries_[cursor_ - 1].mergeKey == mergeKey;
    if (merge) {
        entries_[cursor_ - 1].after = after;
        // A gesture that ends where it began (slider dragged back) is no edit at all.
        if (presetToJson(entries_[cursor_ - 1].before) == presetToJson(after)) {
            entries_.pop_back();
            --cursor_;
            merging_ = false;
        }
        return;
    }
    if (presetToJson(before) == presetToJson(after)) return;
    entries_.resize(cursor_); // drop the redo list
    entries_.push_back({label, mergeKey, before, after});
    if (entries_.size() > limit_) entries_.erase(entries_.begin());
    cursor_ = entries_.size();
    merging_ = !mergeKey.empty();
}

std::optional<Settings> EditHistory::undo() {
    merging_ = false;
    if (!canUndo()) return std::nullopt;
    return entries_[--cursor_].before;
}

std::optional<Settings> EditHistory::redo() {
    merging_ = false;
    if (!canRedo()) return std::nullopt;
    return entries_[cursor_++].after;
}

void EditHistory::clear() {
    entries_.clear();
    cursor_ = 0;
    merging_ = false;
}

} // namespace semshade
