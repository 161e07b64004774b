// The workspace: everything an interactive front-end edits and shows, without any window
// (Tracy's Worker model: the document and the work live here, the UI is a view of them).
// It holds the scene (opened from a spec, reloaded in the background), the settings document
// with undo/redo, dirty flag and autosave, the view options a render request is made from and
// the moving-camera preview policy, and a journal of notes and the current error for the UI.
// Every operation that can fail reports to the journal and leaves the state as it was.
#pragma once

#include "render/Renderer.hpp"
#include "scene/Scene.hpp"
#include "workspace/Autosave.hpp"
#include "workspace/PreviewPolicy.hpp"
#include "workspace/SettingsDocument.hpp"

#include <filesystem>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace semshade {

/// Notes for the user (newest last, the last 50 kept), each also printed as "PREFIX: note" on
/// stdout (scripted tests read them), and the error line shown until dismissed or replaced.
class Journal {
  public:
    explicit Journal(std::string prefix) : prefix_(std::move(prefix)) {}
    void note(const std::string& text);
    void fail(const std::string& text) { error_ = text; }
    void clearError() { error_.clear(); }
    const std::string& error() const { return error_; }
    const std::vector<std::string>& notes() const { return notes_; }
    /// Prints "PREFIX: text" without keeping it as a note (a log line for scripts only).
    void log(const std::string& text) const;

  private:
    std::string prefix_;
    std::string error_;
    std::vector<std::string> notes_;
};

/// How the view is rendered, apart from the settings and the camera.
struct ViewOptions {
    std::string aov = "final";      ///< the buffer shown
    double renderScale = 1.0;       ///< frame pixels per viewport pixel, [0.1, 2]
    std::string device;             ///< cl::selectDevice spec
    ProgressiveOptions progressive; ///< refinement while the camera rests (maxFrames 1: off)
};

/// A scene opened from a spec: loaded, validated, its warnings kept.
struct OpenedScene {
    std::shared_ptr<const Scene> scene;
    std::string spec;
};
/// loadScene + Scene::validate; throws what they throw.
OpenedScene openSceneSpec(const std::string& spec);

class Workspace {
  public:
    /// Opens `sceneSpec`; one that fails is reported and a single sphere keeps the workspace
    /// usable. The document starts as the defaults; `journalPrefix` prefixes printed notes.
    explicit Workspace(const std::string& sceneSpec, std::string journalPrefix = "studio");
    ~Workspace();

    Journal& journal() { return journal_; }
    const Journal& journal() const { return journal_; }

    // ---- scene --------------------------------------------------------------------------
    const Scene& scene() const { return *scene_; }
    const std::shared_ptr<const Scene>& sharedScene() const { return scene_; }
    /// The spec the current scene was opened from.
    const std::string& sceneSpec() const { return sceneSpec_; }
    /// Starts loading `spec` in the background ("" when none is loading: loadingScene()).
    void openScene(const std::string& spec);
    const std::string& loadingScene() const { return loadingSpec_; }
    /// Adopts a finished background load. True when a new scene became current (the caller
    /// drops everything that points into the old one); a load that failed, or whose scene the
    /// document's levels do not fit, is reported and the current scene stays.
    bool pollSceneLoad();
    /// The same, for a scene opened elsewhere (tests): true when adopted.
    bool adoptScene(OpenedScene opened);

    // ---- the document -------------------------------------------------------------------
    const SettingsDocument& document() const { return document_; }
    const Settings& settings() const { return document_.settings(); }
    const RegionLevels& levels() const { return document_.levels(); }
    const std::vector<std::string>& unknownRegionPaths() const { return document_.unknownRegionPaths(); }
    const EditHistory& history() const { return document_.history(); }
    const std::filesystem::path& presetPath() const { return document_.path(); }
    bool dirty() const { return document_.dirty(); }
    /// Validates and applies an edit (SettingsDocument::apply); false (error reported) when invalid.
    bool applyEdit(const std::string& label, const Settings& next, const std::string& mergeKey = {});
    void endGesture() { document_.endGesture(); }
    void undo();
    void redo();
    bool loadPresetFile(const std::filesystem::path& path);
    /// A file or a preset name on the standard search path (`--preset`).
    bool loadPresetArgument(const std::string& nameOrPath);
    bool savePresetTo(const std::filesystem::path& path);
    void revert();

    // ---- autosave -----------------------------------------------------------------------
    /// Autosaves to `file` from now on (tick()); a file left by an earlier session is
    /// available as recoveryText().
    void enableAutosave(const std::filesystem::path& file);
    const Autosave* autosave() const { return autosave_ ? &*autosave_ : nullptr; }
    const std::optional<std::string>& recoveryText() const { return recoveryText_; }
    /// Applies the recovery file as an edit (undoable); the offer is gone either way.
    void recover();
    /// Removes the recovery file and the offer.
    void discardRecovery();
    /// Periodic work at `now` (seconds): the autosave.
    void tick(double now);
    /// When tick() next has work (+infinity: none).
    double nextTick() const;

    // ---- view ---------------------------------------------------------------------------
    const ViewOptions& view() const { return view_; }
    void setViewAov(const std::string& aov) { view_.aov = aov; }
    void setRenderScale(double scale);
    void setDevice(const std::string& spec) { view_.device = spec; }
    void setProgressive(const ProgressiveOptions& p);
    PreviewPolicy& preview() { return preview_; }
    const PreviewPolicy& preview() const { return preview_; }

  private:
    void reportUnknownRegionPaths();

    Journal journal_;
    std::string sceneSpec_; ///< before scene_: the constructor's initialScene() sets it
    std::shared_ptr<const Scene> scene_;
    std::string loadingSpec_;
    std::future<OpenedScene> sceneLoad_;
    SettingsDocument document_;
    std::optional<Autosave> autosave_;
    std::optional<std::string> recoveryText_;
    ViewOptions view_;
    PreviewPolicy preview_;
};

} // namespace semshade
