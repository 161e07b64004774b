// The document being edited: one Settings value with the preset file it came from, undo/redo,
// a dirty flag (differs from the file as loaded or saved) and the semantic levels it yields on
// the current scene. Every change is validated first and leaves the document untouched when it
// fails; the version number changes whenever the current settings do, so a renderer that
// watches it sees every edit, undo and load.
#pragma once

#include "preset/Settings.hpp"
#include "scene/RegionLevels.hpp"
#include "scene/Scene.hpp"
#include "workspace/EditHistory.hpp"

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace semshade {

class SettingsDocument {
  public:
    /// Default settings on `scene`, no file, empty history, clean.
    explicit SettingsDocument(std::shared_ptr<const Scene> scene);

    const Settings& settings() const { return settings_; }
    uint64_t version() const { return version_; }
    const RegionLevels& levels() const { return *levels_; }
    /// Region-flag paths of the settings that name no node of the scene (kept, written back).
    const std::vector<std::string>& unknownRegionPaths() const { return unknownPaths_; }
    const EditHistory& history() const { return history_; }
    const Scene& scene() const { return *scene_; }
    /// The preset file being edited (empty: untitled).
    const std::filesystem::path& path() const { return path_; }
    bool dirty() const { return dirty_; }

    /// Validates `next` (validateSettings) and makes it current, recorded for undo (merged into
    /// the running gesture when `mergeKey` matches). Returns whether the history gained or
    /// changed a step. Throws std::invalid_argument naming the parameter; nothing changes then.
    bool apply(const std::string& label, const Settings& next, const std::string& mergeKey = {});
    void endGesture() { history_.endGesture(); }
    /// Step back / forward; false when there is nothing to undo / redo. Throws
    /// std::invalid_argument when the step's settings do not fit this scene (a step recorded
    /// on another scene); the history position is restored then.
    bool undo();
    bool redo();

    /// Loads a preset file as the new document (history cleared, clean). Throws on any error
    /// (file, JSON path, levels that do not fit the scene); nothing changes then.
    void load(const std::filesystem::path& path);
    /// Writes the settings atomically; the document then edits `path` and is clean. Throws
    /// std::invalid_argument for shipped presets (read-only) and on write errors.
    void saveTo(const std::filesystem::path& path);
    /// Back to the file as on disk (or the defaults when untitled); history kept.
    void revert();
    /// The same settings on another scene; throws std::invalid_argument ("the preset's levels
    /// do not fit it: ...") when they do not fit, keeping the old scene.
    void setScene(std::shared_ptr<const Scene> scene);

  private:
    void adopt(const Settings& s, std::unique_ptr<RegionLevels> levels);
    void reset(const Settings& s, const std::filesystem::path& path, bool clearHistory);

    std::shared_ptr<const Scene> scene_;
    Settings settings_;
    std::unique_ptr<RegionLevels> levels_;
    std::vector<std::string> unknownPaths_;
    EditHistory history_;
    std::filesystem::path path_;
    std::string savedJson_; ///< presetToJson of the file as loaded / saved: dirty = differs
    uint64_t version_ = 1;
    bool dirty_ = false; ///< kept current on every change: presetToJson of a big preset is slow
};

} // namespace semshade
