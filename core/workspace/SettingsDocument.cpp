// The settings document (SettingsDocument.hpp): validated edits, undo/redo, load/save, dirty.
#include "workspace/SettingsDocument.hpp"

#include "preset/Preset.hpp"
#include "preset/PresetLibrary.hpp"
#include "workspace/SettingsValidation.hpp"

#include <stdexcept>

namespace semshade {

SettingsDocument::SettingsDocument(std::shared_ptr<const Scene> scene) : scene_(std::move(scene)) {
    levels_ = std::make_unique<RegionLevels>(*scene_, settings_);
    savedJson_ = presetToJson(settings_);
    resolveRegionFlags(*scene_, settings_, &unknownPaths_);
}

// The one place settings become current: levels (already validated), unknown region paths
// and the version renderers watch.
void SettingsDocument::adopt(const Settings& s, std::unique_ptr<RegionLevels> levels) {
    levels_ = std::move(levels);
    settings_ = s;
    unknownPaths_.clear();
    resolveRegionFlags(*scene_, settings_, &unknownPaths_);
    dirty_ = presetToJson(settings_) != savedJson_;
    ++version_;
}

void SettingsDocument::reset(const Settings& s, const std::filesystem::path& path, bool clearHistory) {
    auto levels = validateSettings(*scene_, s); // first: nothing changes on error
    path_ = path;
    savedJson_ = presetToJson(s);
    if (clearHistory) history_.clear();
    adopt(s, std::move(levels));
}

bool SettingsDocument::apply(const std::string& label, const Settings& next, const std::string& mergeKey) {
    auto levels = validateSettings(*scene_, next);
    const size_t entries = history_.size(), position = history_.position();
    history_.record(label, settings_, next, mergeKey);
    adopt(next, std::move(levels));
    return history_.size() != entries || history_.position() != position;
}

bool SettingsDocument::undo() {
    const auto s = history_.undo();
    if (!s) return false;
    try {
        adopt(*s, validateSettings(*scene_, *s));
    } catch (const std::invalid_argument& e) {
        history_.redo();
        throw std::invalid_argument(std::string("cannot undo on this scene: ") + e.what());
    }
    return true;
}

bool SettingsDocument::redo() {
    const auto s = history_.redo();
    if (!s) return false;
    try {
        adopt(*s, validateSettings(*scene_, *s));
    } catch (const std::invalid_argument& e) {
        history_.undo();
        throw std::invalid_argument(std::string("cannot redo on this scene: ") + e.what());
    }
    return true;
}

void SettingsDocument::load(const std::filesystem::path& path) {
    reset(loadPreset(path), path, true);
}

void SettingsDocument::saveTo(const std::filesystem::path& path) {
    if (isShippedPreset(path))
        throw std::invalid_argument(path.string() + ": shipped presets are read-only; save a copy under " +
                                    userPresetDir().string());
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
    savePreset(path, settings_);
    path_ = path;
    savedJson_ = presetToJson(settings_);
    dirty_ = false;
}

void SettingsDocument::revert() {
    if (path_.empty())
        reset(Settings{}, {}, false);
    else
        reset(loadPreset(path_), path_, true);
}

void SettingsDocument::setScene(std::shared_ptr<const Scene> scene) {
    std::unique_ptr<RegionLevels> levels;
    try {
        levels = validateSettings(*scene, settings_);
    } catch (const std::exception& e) {
        throw std::invalid_argument(std::string("the preset's levels do not fit it: ") + e.what());
    }
    scene_ = std::move(scene);
    adopt(settings_, std::move(levels));
}

} // namespace semshade
