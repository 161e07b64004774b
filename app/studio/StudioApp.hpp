// The studio: one window, the document being edited (a preset's Settings with undo/redo and
// a dirty marker), the orbit camera, the render worker and the last frame. Panels (one file
// each) draw from and edit this state; every edit goes through applyEdit(), every pixel
// through the Renderer on the worker thread.
#pragma once

#include "CameraController.hpp"
#include "EditHistory.hpp"
#include "GlTexture.hpp"
#include "RegionFlags.hpp"
#include "RenderWorker.hpp"
#include "preset/Settings.hpp"
#include "scene/RegionLevels.hpp"
#include "scene/Scene.hpp"

#include <atomic>
#include <filesystem>
#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

struct GLFWwindow;

namespace semshade::studio {

struct StudioOptions {
    std::string scene = "builtin:hiv";
    std::string preset; ///< file, or the name of a shipped preset
    std::string device;
    int width = 1600, height = 1000;
    int frames = 0;         ///< > 0: exit once this many UI frames ran and the latest frame is shown
    std::string screenshot; ///< with frames: write the window as PNG before exiting
    bool noIni = false;     ///< no ImGui layout file (tests)
    bool paint = false;     ///< start in paint mode
    std::string view = "final";
    double renderScale = 1.0;
    int refineFrames = 64; ///< progressive refinement: most frames accumulated at rest (1: off)
};

enum class ViewportMode { Navigate, Paint };

/// Paint value: explicitly off, explicitly on, or back to inherit.
enum class PaintValue { Off, On, Inherit };

class StudioApp {
  public:
    static constexpr int kThumbnailWidth = 160; ///< pixels of each buffer thumbnail (Fig. 4 grid)
    explicit StudioApp(StudioOptions options);
    ~StudioApp();
    /// Runs until the window closes; returns the exit status.
    int run();

    // ---- the document -------------------------------------------------------------------
    const Settings& settings() const { return settings_; }
    /// Validates `next` (levels and thresholds, every table parameter) and makes it current,
    /// recorded for undo. Returns false and sets the error line when invalid (state kept).
    bool applyEdit(const std::string& label, const Settings& next, const std::string& mergeKey = {});
    void endGesture() { history_.endGesture(); }
    void undo();
    void redo();
    const EditHistory& history() const { return history_; }
    bool dirty() const;
    const std::filesystem::path& presetPath() const { return presetPath_; }
    /// Loads a preset (replacing the document); errors go to the error line, state kept.
    bool loadPresetFile(const std::filesystem::path& path);
    bool savePresetTo(const std::filesystem::path& path);
    void save(); ///< to presetPath(), or opens "save as" when there is none or it is shipped (read-only)
    void openSaveAs(); ///< "save as", suggesting the edited file or a user copy of a shipped preset
    void revert();
    /// Runs `action` now, or after the user confirms discarding unsaved changes.
    void confirmDiscard(const std::string& what, std::function<void()> action);
    /// Semantic levels of the current settings (thresholds, names, select()).
    const RegionLevels& levels() const { return *levels_; }
    const std::vector<std::string>& unknownRegionPaths() const { return unknownPaths_; }

    // ---- scene, camera, frame -----------------------------------------------------------
    const Scene& scene() const { return *scene_; }
    /// The spec the current scene was opened from ("builtin:hiv?scale=0.5", a file path).
    const std::string& sceneSpec() const { return sceneSpec_; }
    /// Loads a scene in the background; once loaded it replaces the current one (camera
    /// reframed, document kept: flags for paths the new scene lacks are kept and listed). A
    /// scene that fails to load, or that the preset's levels do not fit, is reported in the
    /// error line and the current scene stays.
    void openScene(const std::string& spec);
    /// The spec being loaded ("" when none).
    const std::string& loadingScene() const { return loadingSpec_; }
    CameraController& camera() { return *camera_; }
    RenderWorker& worker() { return *worker_; }
    /// The last finished frame (nullopt before the first).
    const std::optional<RenderResult>& frame() const { return frame_; }
    /// Number of the newest view request (frame()->id equals it once that view is shown).
    uint64_t lastSubmitted() const { return lastSubmittedId_; }
    GlTexture& viewTexture() { return viewTexture_; }
    /// The inspector's grid: one texture per buffer of the last frame that carried thumbnails.
    struct ThumbnailTexture {
        std::string name, note;
        std::unique_ptr<GlTexture> texture;
    };
    const std::vector<ThumbnailTexture>& thumbnails() const { return thumbnails_; }
    /// Compartment holding the molecule of every pixel of the last frame (-1: background).
    const std::vector<int>& pixelNodes() const { return pixelNodes_; }
    /// Semantic level paint mode works at (from the last frame).
    int paintLevel() const { return paintLevel_; }
    /// Level used for painting: the dominant one of k, k+1 at the last frame's distance.
    static int dominantLevel(const LevelSelection& s) { return s.t < 0.5f ? s.levelK : s.levelK1; }
    /// Highlights `node` in the viewport texture (-1: none): with its descendants (a hierarchy
    /// selection), or only where it is the region at the paint level (paint hover).
    void setHighlight(int node, bool withDescendants);
    int highlighted() const { return highlighted_; }

    // ---- viewport and tool state (panels read and write these) --------------------------
    ViewportMode mode = ViewportMode::Navigate;
    RegionFlag paintFlag = RegionFlag::CastsShadow;
    PaintValue paintValue = PaintValue::Off;
    int brushRadius = 0; ///< pixels; 0 = the region under the cursor only
    std::string viewAov = "final";
    double renderScale = 1.0;
    std::string deviceSpec;
    ProgressiveOptions progressive;            ///< refinement while the camera rests (maxFrames 1: off)
    bool thumbnailsWanted = false;             ///< set each UI frame by the visible thumbnail grid
    int viewportWidth = 0, viewportHeight = 0; ///< size of the image area in window pixels
    int selectedNode = -1;                     ///< hierarchy selection, highlighted in the viewport
    int probeX = -1, probeY = -1;              ///< frame pixel under the cursor (last hovered)
    bool saveAsOpen = false;
    std::string saveAsPath;
    std::string error;                 ///< last user error, shown until dismissed or replaced
    std::vector<std::string> messages; ///< export / save messages, newest last
    double uiFps = 0.0;
    /// UI frames per second while the worker rendered (the responsiveness requirement).
    double uiFpsWhileRendering() const { return busyTime_ > 0.0 ? double(busyFrames_) / busyTime_ : 0.0; }

    void addMessage(const std::string& m);
    /// Enter went down this UI frame (ImGui 1.86 misses a press and release inside one frame).
    bool enterPressed() const { return enterPressed_; }

  private:
    void initWindow();
    void shutdownWindow();
    void frameBegin();
    void layoutAndDraw();
    void handleShortcuts();
    /// Both return whether anything changed that the UI shows.
    bool pollWorker();
    bool pollSceneLoad();
    /// The earliest time something must happen without any event (the resting camera's full
    /// view, an autosave, the text cursor's blink), +infinity when nothing is due: the loop
    /// then sleeps in glfwWaitEvents() until input or the worker wakes it.
    double nextDeadline() const;
    /// Input arrived: ImGui reacts over the next frames (hover, clicks, double-clicks, key
    /// repeat), so the loop draws at the full rate until kSettleSeconds after the last input.
    void noteInput();
    static void installInputCallbacks(GLFWwindow* w);
    void submitIfChanged();
    void drawModals();
    void autosave();
    void adopt(const Settings& s, std::unique_ptr<RegionLevels> levels);
    void setDocument(const Settings& s, const std::filesystem::path& path, bool clearHistory);
    void rebuildLevels();
    void updateTitle();
    bool takeScreenshot(const std::string& path, int w, int h);

    StudioOptions options_;
    GLFWwindow* window_ = nullptr;
    std::string iniPath_;
    std::filesystem::path configDir_;

    std::shared_ptr<const Scene> scene_;
    std::string sceneSpec_;
    std::string loadingSpec_;
    std::future<Scene> sceneLoad_;
    uint64_t sceneFirstId_ = 0; ///< results numbered below belong to an earlier scene
    std::unique_ptr<CameraController> camera_;
    std::unique_ptr<RenderWorker> worker_;

    Settings settings_;
    std::string savedJson_; ///< presetToJson of the file as loaded / saved: dirty = differs
    std::filesystem::path presetPath_;
    EditHistory history_;
    uint64_t settingsVersion_ = 1;
    std::unique_ptr<RegionLevels> levels_;
    std::vector<std::string> unknownPaths_;
    /// The region-flag paths of the preset that name no node of this scene, as one message.
    void reportUnknownRegionPaths();

    // Last submitted request, to submit only on change.
    struct Submitted {
        uint64_t settingsVersion = 0;
        glm::dvec3 viewDir{0.0}, up{0.0}, pan{0.0};
        double distance = 0.0;
        int width = 0, height = 0;
        std::string viewAov, device;
        int refineFrames = 0;
        double refineTolerance = 0.0;
        bool thumbnails = false;
        bool preview = false;
        bool operator==(const Submitted&) const = default;
    } submitted_;
    uint64_t lastSubmittedId_ = 0;
    // The camera as last seen, and when it last changed: previews until it rests kRestSeconds.
    struct CameraKey {
        glm::dvec3 viewDir{0.0}, up{0.0}, pan{0.0};
        double distance = 0.0;
        bool operator==(const CameraKey&) const = default;
    };
    static constexpr double kRestSeconds = 0.2;
    std::optional<CameraKey> lastCamera_;
    double lastCameraMove_ = -1e9;
    int lastViewportW_ = -1, lastViewportH_ = -1;
    bool framed_ = false;

    std::optional<RenderResult> frame_;
    GlTexture viewTexture_;
    std::vector<ThumbnailTexture> thumbnails_;
    std::vector<int> pixelNodes_;
    int paintLevel_ = 0;
    int highlighted_ = -1;
    bool highlightDescendants_ = true;

    // Confirm-discard modal.
    std::string confirmWhat_;
    std::function<void()> confirmAction_;
    bool confirmOpen_ = false;
    bool quitRequested_ = false;
    bool recoveryOffered_ = false;
    std::optional<std::string> recoveryText_;
    std::string autosavedJson_;
    double lastAutosave_ = 0.0;

    // Key presses as GLFW delivered them. ImGui 1.86 keeps only key state per frame, so a
    // press and release inside one frame (xdotool, fast typists) would be lost.
    struct KeyPress {
        int key, mods;
    };
    std::vector<KeyPress> keyPresses_;
    bool enterPressed_ = false; ///< this frame (modal dialogs)
    static void keyCallback(GLFWwindow* w, int key, int scancode, int action, int mods);

    // Event-driven drawing: full rate while something moves, renders or input just arrived;
    // otherwise a frame only when something changed, and none at all while nothing does.
    static constexpr double kSettleSeconds = 0.5;
    double settleUntil_ = 0.0;            ///< draw at the full rate until then (input)
    int framesToDraw_ = 0;                ///< further frames owed to a change (a new frame, a message)
    std::atomic<bool> workerWoke_{false}; ///< set by the worker's wake-up (any thread)

    // UI rate while the worker renders (the responsiveness requirement).
    long busyFrames_ = 0;
    double busyTime_ = 0.0;
};

} // namespace semshade::studio
