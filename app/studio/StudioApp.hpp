// The studio: one window over a Workspace (core/workspace: the document with undo/redo, dirty
// marker and autosave, the scene, the view options and the preview policy), plus what only a
// window has: the orbit camera, the render worker, the last frame's textures and the tools.
// Panels (one file each) draw from this state; every edit goes through ws().applyEdit(),
// every pixel through the Renderer on the worker thread.
#pragma once

#include "CameraController.hpp"
#include "GlTexture.hpp"
#include "RegionFlags.hpp"
#include "RenderWorker.hpp"
#include "preset/Settings.hpp"
#include "scene/RegionLevels.hpp"
#include "scene/Scene.hpp"
#include "workspace/Workspace.hpp"

#include <atomic>
#include <filesystem>
#include <functional>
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

/// The viewport's tools, as the toolbar, the hierarchy and the viewport set them.
struct ToolState {
    ViewportMode mode = ViewportMode::Navigate;
    RegionFlag paintFlag = RegionFlag::CastsShadow;
    PaintValue paintValue = PaintValue::Off;
    int brushRadius = 0;          ///< pixels; 0 = the region under the cursor only
    int selectedNode = -1;        ///< hierarchy selection, highlighted in the viewport
    int probeX = -1, probeY = -1; ///< frame pixel under the cursor (last hovered)
};

class StudioApp {
  public:
    static constexpr int kThumbnailWidth = 160; ///< pixels of each buffer thumbnail (Fig. 4 grid)
    explicit StudioApp(StudioOptions options);
    ~StudioApp();
    /// Runs until the window closes; returns the exit status.
    int run();

    /// The document, scene, view options and journal (core/workspace): panels edit the
    /// settings only through ws().applyEdit() (validated, undoable).
    Workspace& ws() { return ws_; }
    ToolState tools;

    // ---- document actions that need a dialog ---------------------------------------------
    void save(); ///< to the preset's file, or opens "save as" when there is none or it is shipped (read-only)
    void openSaveAs(); ///< "save as", suggesting the edited file or a user copy of a shipped preset
    /// Runs `action` now, or after the user confirms discarding unsaved changes.
    void confirmDiscard(const std::string& what, std::function<void()> action);

    // ---- camera, frame ------------------------------------------------------------------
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
    /// Semantic level paint mode works at (from the last frame).
    int paintLevel() const { return paintLevel_; }
    /// Level used for painting: the dominant one of k, k+1 at the last frame's distance.
    static int dominantLevel(const LevelSelection& s) { return s.t < 0.5f ? s.levelK : s.levelK1; }
    /// Highlights `node` in the viewport texture (-1: none): with its descendants (a hierarchy
    /// selection), or only where it is the region at the paint level (paint hover).
    void setHighlight(int node, bool withDescendants);

    // ---- what panels report each UI frame -----------------------------------------------
    /// Size of the image area in window pixels (0, 0: no viewport this frame).
    void setViewportSize(int w, int h) { viewportWidth_ = w, viewportHeight_ = h; }
    int viewportWidth() const { return viewportWidth_; }
    int viewportHeight() const { return viewportHeight_; }
    /// The visible thumbnail grid asks for every buffer, shrunk, with the next frames.
    void requestThumbnails() { thumbnailsWanted_ = true; }
    double uiFps() const { return uiFps_; }
    /// UI frames per second while the worker rendered (the responsiveness requirement).
    double uiFpsWhileRendering() const { return busyTime_ > 0.0 ? double(busyFrames_) / busyTime_ : 0.0; }
    /// Enter went down this UI frame (ImGui 1.86 misses a press and release inside one frame).
    bool enterPressed() const { return enterPressed_; }

  private:
    // Window, input and layout (StudioWindow.cpp, StudioLayout.cpp).
    void initWindow();
    void shutdownWindow();
    void layoutAndDraw();
    void drawConfirmModal();
    void drawRecoveryModal();
    void drawSaveAsModal();
    void handleShortcuts();
    void handleKey(int key, int mods);
    static void installInputCallbacks(GLFWwindow* w);
    static void keyCallback(GLFWwindow* w, int key, int scancode, int action, int mods);
    /// Input arrived: ImGui reacts over the next frames (hover, clicks, double-clicks, key
    /// repeat), so the loop draws at the full rate until kSettleSeconds after the last input.
    void noteInput();
    bool takeScreenshot(const std::string& path, int w, int h);
    void updateTitle();

    // Frame loop (StudioApp.cpp). Both polls return whether anything changed that the UI shows.
    bool pollWorker();
    bool pollSceneLoad();
    void adoptFrame(RenderResult r);
    void submitIfChanged();
    /// Waits for the next UI frame's events; returns the deadline it waited for.
    double waitForEvents(double lastFrame);
    /// Whether the loop draws at the full rate now.
    bool live() const;
    /// Scripted runs (--frames): go on, draw one last frame (with the screenshot, if any) or
    /// stop now; failures set `status`.
    enum class ScriptStep { Continue, Finish, Stop };
    ScriptStep scriptedRunStep(long uiFrames, double start, int& status);
    void drawUiFrame(bool screenshotNow, int& status, bool& stop);
    /// The earliest time something must happen without any event (the resting camera's full
    /// view, an autosave, the text cursor's blink), +infinity when nothing is due: the loop
    /// then sleeps in glfwWaitEvents() until input or the worker wakes it.
    double nextDeadline() const;

    StudioOptions options_;
    Workspace ws_;
    GLFWwindow* window_ = nullptr;
    std::string iniPath_;
    std::filesystem::path configDir_;
    std::string title_;

    uint64_t sceneFirstId_ = 0; ///< results numbered below belong to an earlier scene
    std::unique_ptr<CameraController> camera_;
    std::unique_ptr<RenderWorker> worker_;

    int viewportWidth_ = 0, viewportHeight_ = 0;
    bool thumbnailsWanted_ = false; ///< set each UI frame by the visible thumbnail grid
    bool saveAsOpen_ = false;
    std::string saveAsPath_;

    // Last submitted request, to submit only on change.
    struct Submitted {
        uint64_t settingsVersion = 0;
        CameraPose pose;
        int width = 0, height = 0;
        std::string viewAov, device;
        int refineFrames = 0;
        double refineTolerance = 0.0;
        bool thumbnails = false;
        bool preview = false;
        bool operator==(const Submitted&) const = default;
    } submitted_;
    uint64_t lastSubmittedId_ = 0;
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

    // Key presses as GLFW delivered them. ImGui 1.86 keeps only key state per frame, so a
    // press and release inside one frame (xdotool, fast typists) would be lost.
    struct KeyPress {
        int key, mods;
    };
    std::vector<KeyPress> keyPresses_;
    bool enterPressed_ = false; ///< this frame (modal dialogs)

    // Event-driven drawing: full rate while something moves, renders or input just arrived;
    // otherwise a frame only when something changed, and none at all while nothing does.
    static constexpr double kSettleSeconds = 0.5;
    double settleUntil_ = 0.0;            ///< draw at the full rate until then (input)
    int framesToDraw_ = 0;                ///< further frames owed to a change (a new frame, a message)
    std::atomic<bool> workerWoke_{false}; ///< set by the worker's wake-up (any thread)
    bool wasBusy_ = false;
    bool lastFrameLive_ = false; ///< the last UI frame was drawn at the full rate

    // UI rate (the responsiveness requirement: also while the worker renders).
    double uiFps_ = 0.0;
    long busyFrames_ = 0;
    double busyTime_ = 0.0;
};

} // namespace semshade::studio
