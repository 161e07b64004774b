// The studio window (StudioApp.hpp): document, undo history, camera, render worker, panels, frame loop.
#include "StudioApp.hpp"

#include "Panels.hpp"
#include "io/Image.hpp"
#include "io/InputFile.hpp"
#include "preset/ParameterTable.hpp"
#include "preset/Preset.hpp"
#include "preset/PresetLibrary.hpp"
#include "scene/SceneSource.hpp"

#include <GLFW/glfw3.h>
#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace semshade::studio {
namespace {

double now() {
    return glfwGetTime();
}

std::filesystem::path userConfigDir() {
    if (const char* x = std::getenv("XDG_CONFIG_HOME"); x && *x) return std::filesystem::path(x) / "semshade";
    if (const char* h = std::getenv("HOME"); h && *h)
        return std::filesystem::path(h) / ".config" / "semshade";
    return std::filesystem::temp_directory_path() / "semshade-config";
}

std::string readText(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

void glfwErrorCallback(int code, const char* text) {
    std::fprintf(stderr, "semshade-studio: GLFW error %d: %s\n", code, text);
}

} // namespace

StudioApp::StudioApp(StudioOptions options) : options_(std::move(options)) {
    viewAov = options_.view;
    renderScale = std::clamp(options_.renderScale, 0.1, 2.0);
    deviceSpec = options_.device;
    progressive.maxFrames = std::max(options_.refineFrames, 1);
    if (options_.paint) mode = ViewportMode::Paint;
    configDir_ = userConfigDir();

    // Scene: a broken scene file is reported in the UI; a single sphere keeps the studio usable.
    sceneSpec_ = options_.scene;
    try {
        Scene s = loadScene(options_.scene);
        s.validate();
        scene_ = std::make_shared<const Scene>(std::move(s));
        for (const auto& w : scene_->warnings) addMessage("warning: " + w);
    } catch (const std::exception& e) {
        error = std::string("scene: ") + e.what();
        scene_ = std::make_shared<const Scene>(makeSphereScene());
        sceneSpec_ = "builtin:sphere";
    }
    camera_ =
        std::make_unique<CameraController>(*scene_, double(options_.width) / std::max(options_.height, 1));
    levels_ = std::make_unique<RegionLevels>(*scene_, settings_);
    savedJson_ = presetToJson(settings_);
    if (!options_.preset.empty()) {
        try {
            loadPresetFile(resolvePreset(options_.preset));
        } catch (const std::invalid_argument& e) {
            error = "--preset " + options_.preset + ": " + e.what();
        }
    }

    // A recovery file left by a session that did not end cleanly.
    const auto recovery = configDir_ / "recovery.json";
    if (options_.frames == 0 && std::filesystem::exists(recovery)) recoveryText_ = readText(recovery);
}

StudioApp::~StudioApp() {
    shutdownWindow();
}

void StudioApp::addMessage(const std::string& m) {
    std::printf("studio: %s\n", m.c_str());
    std::fflush(stdout);
    messages.push_back(m);
    if (messages.size() > 50) messages.erase(messages.begin());
}

// ---- document ----------------------------------------------------------------------------

bool StudioApp::applyEdit(const std::string& label, const Settings& next, const std::string& mergeKey) {
    try {
        // Every table parameter must survive its own validation (ranges, non-zero directions);
        // levels and thresholds are checked by RegionLevels exactly as the Renderer will.
        Settings scratch = next;
        for (const auto& def : parameterTable())
            def.set(scratch, def.get(next));
        auto lv = std::make_unique<RegionLevels>(*scene_, next);
        const size_t entries = history_.size(), position = history_.position();
        history_.record(label, settings_, next, mergeKey);
        // Each new undo step is logged (scripted tests read which region a click painted).
        if (history_.size() != entries || history_.position() != position) {
            std::printf("studio: edit %s\n", label.c_str());
            std::fflush(stdout);
        }
        adopt(next, std::move(lv));
        return true;
    } catch (const std::invalid_argument& e) {
        error = e.what();
        return false;
    }
}

// The one place settings become current: levels (already validated), unknown region paths,
// the version the render worker watches, and the title's dirty marker.
void StudioApp::adopt(const Settings& s, std::unique_ptr<RegionLevels> levels) {
    levels_ = std::move(levels);
    settings_ = s;
    unknownPaths_.clear();
    resolveRegionFlags(*scene_, settings_, &unknownPaths_);
    ++settingsVersion_;
    updateTitle();
}

void StudioApp::setDocument(const Settings& s, const std::filesystem::path& path, bool clearHistory) {
    auto levels = std::make_unique<RegionLevels>(*scene_, s); // validates first
    presetPath_ = path;
    savedJson_ = presetToJson(s);
    if (clearHistory) history_.clear();
    adopt(s, std::move(levels));
}

void StudioApp::undo() {
    if (auto s = history_.undo()) {
        try {
            adopt(*s, std::make_unique<RegionLevels>(*scene_, *s));
        } catch (const std::invalid_argument& e) { // a step recorded on another scene
            history_.redo();
            error = std::string("cannot undo on this scene: ") + e.what();
        }
    }
}

void StudioApp::redo() {
    if (auto s = history_.redo()) {
        try {
            adopt(*s, std::make_unique<RegionLevels>(*scene_, *s));
        } catch (const std::invalid_argument& e) {
            history_.undo();
            error = std::string("cannot redo on this scene: ") + e.what();
        }
    }
}

bool StudioApp::dirty() const {
    return presetToJson(settings_) != savedJson_;
}

bool StudioApp::loadPresetFile(const std::filesystem::path& path) {
    try {
        const Settings s = loadPreset(path);
        (void)RegionLevels(*scene_, s); // thresholds/levels must fit this scene
        setDocument(s, path, true);
        addMessage("loaded " + path.string());
        reportUnknownRegionPaths();
        return true;
    } catch (const std::exception& e) {
        error = e.what();
        return false;
    }
}

bool StudioApp::savePresetTo(const std::filesystem::path& path) {
    try {
        if (isShippedPreset(path))
            throw std::invalid_argument(path.string() + ": shipped presets are read-only; save a copy under " +
                                        userPresetDir().string());
        if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
        savePreset(path, settings_);
        presetPath_ = path;
        savedJson_ = presetToJson(settings_);
        std::error_code ec;
        std::filesystem::remove(configDir_ / "recovery.json", ec);
        autosavedJson_.clear();
        updateTitle();
        addMessage("saved " + path.string());
        return true;
    } catch (const std::exception& e) {
        error = e.what();
        return false;
    }
}

void StudioApp::save() {
    if (presetPath_.empty() || isShippedPreset(presetPath_)) {
        openSaveAs();
        return;
    }
    savePresetTo(presetPath_);
}

void StudioApp::openSaveAs() {
    saveAsOpen = true;
    // Next to the file being edited; a shipped or new preset gets a copy in the user's folder.
    if (presetPath_.empty()) saveAsPath = userPresetPath("untitled").string();
    else if (isShippedPreset(presetPath_)) saveAsPath = userPresetPath(presetPath_.stem().string()).string();
    else saveAsPath = presetPath_.string();
}

void StudioApp::revert() {
    if (presetPath_.empty()) {
        setDocument(Settings{}, {}, false);
        return;
    }
    const auto path = presetPath_;
    loadPresetFile(path);
}

void StudioApp::confirmDiscard(const std::string& what, std::function<void()> action) {
    if (!dirty()) {
        action();
        return;
    }
    confirmWhat_ = what;
    confirmAction_ = std::move(action);
    confirmOpen_ = true;
}

void StudioApp::openScene(const std::string& spec) {
    if (spec.empty()) {
        error = "scene: give a file path or a builtin: name";
        return;
    }
    if (!loadingSpec_.empty()) {
        error = "scene: still loading " + loadingSpec_;
        return;
    }
    loadingSpec_ = spec;
    addMessage("loading scene " + spec);
    sceneLoad_ = std::async(std::launch::async, [spec] {
        Scene s = loadScene(spec);
        s.validate();
        return s;
    });
}

bool StudioApp::pollSceneLoad() {
    if (loadingSpec_.empty() || !sceneLoad_.valid() ||
        sceneLoad_.wait_for(std::chrono::seconds(0)) != std::future_status::ready)
        return false;
    const std::string spec = std::exchange(loadingSpec_, {});
    std::shared_ptr<const Scene> next;
    std::unique_ptr<RegionLevels> levels;
    try {
        next = std::make_shared<const Scene>(sceneLoad_.get());
        try {
            levels = std::make_unique<RegionLevels>(*next, settings_);
        } catch (const std::exception& e) {
            throw std::invalid_argument(std::string("the preset's levels do not fit it: ") + e.what());
        }
    } catch (const std::exception& e) {
        error = "scene " + spec + ": " + e.what() + " (kept " + sceneSpec_ + ")";
        addMessage("scene " + spec + " not opened: " + e.what());
        return true;
    }
    // Everything that points into the old scene goes; the document stays.
    worker_->setScene(next);
    scene_ = std::move(next);
    sceneSpec_ = spec;
    camera_ = std::make_unique<CameraController>(*scene_, double(std::max(viewportWidth, 1)) /
                                                              std::max(viewportHeight, 1));
    framed_ = false;
    frame_.reset();
    pixelNodes_.clear();
    thumbnails_.clear();
    selectedNode = highlighted_ = -1;
    probeX = probeY = -1;
    sceneFirstId_ = lastSubmittedId_ + 1;
    submitted_ = Submitted{};
    adopt(settings_, std::move(levels));
    addMessage("opened scene " + spec + " (" + std::to_string(scene_->instances.size()) + " instances, " +
               std::to_string(scene_->nodes.size()) + " compartments)");
    for (const auto& w : scene_->warnings) addMessage("warning: " + w);
    reportUnknownRegionPaths();
    return true;
}

void StudioApp::reportUnknownRegionPaths() {
    // One message for all: a preset made for another scene can name tens of thousands of paths.
    if (unknownPaths_.empty()) return;
    std::string names;
    const size_t shown = std::min<size_t>(unknownPaths_.size(), 3);
    for (size_t i = 0; i < shown; ++i) names += (i ? ", '" : "'") + io::quoteForMessage(unknownPaths_[i], 60) + "'";
    if (unknownPaths_.size() > shown) names += " and " + std::to_string(unknownPaths_.size() - shown) + " more";
    addMessage("region flags for " + std::to_string(unknownPaths_.size()) + " path" +
               (unknownPaths_.size() == 1 ? "" : "s") + " name no node of " + scene_->name + " (kept, written back): " +
               names);
}

void StudioApp::rebuildLevels() {
    levels_ = std::make_unique<RegionLevels>(*scene_, settings_);
}

void StudioApp::updateTitle() {
    if (!window_) return;
    const std::string name = presetPath_.empty() ? "untitled" : presetPath_.filename().string();
    const std::string title = "semshade studio - " + name + (dirty() ? " *" : "") + " - " + scene_->name;
    glfwSetWindowTitle(window_, title.c_str());
}

// ---- frames ------------------------------------------------------------------------------

void StudioApp::setHighlight(int node, bool withDescendants) {
    if (!frame_ || !frame_->ok) return;
    if (node == highlighted_ && withDescendants == highlightDescendants_ && viewTexture_.valid()) return;
    highlighted_ = node;
    highlightDescendants_ = withDescendants;
    const DisplayImage& d = frame_->display;
    if (node < 0 || pixelNodes_.size() != size_t(d.width) * size_t(d.height)) {
        viewTexture_.upload(d.width, d.height, d.rgba);
        return;
    }
    // Which compartments light up (nodes are stored parents first): the node and everything
    // below it, or exactly the pixels whose region at the paint level is this node.
    std::vector<char> under(scene_->nodes.size(), 0);
    for (size_t i = 0; i < under.size(); ++i) {
        if (withDescendants) {
            under[i] =
                int(i) == node || (scene_->nodes[i].parent >= 0 && under[size_t(scene_->nodes[i].parent)]);
        } else {
            under[i] = scene_->ancestorAtDepth(int(i), paintLevel_) == node;
        }
    }
    // Whatever the scene's colours, the region stands out: everything else is dimmed, the
    // region itself is lifted toward white.
    std::vector<uint8_t> rgba = d.rgba;
    for (size_t p = 0; p < pixelNodes_.size(); ++p) {
        const int n = pixelNodes_[p];
        uint8_t* px = &rgba[p * 4];
        const bool in = n >= 0 && under[size_t(n)];
        for (int c = 0; c < 3; ++c)
            px[c] = in ? uint8_t((px[c] * 3 + 255) / 4) : uint8_t(px[c] * 2 / 5);
    }
    viewTexture_.upload(d.width, d.height, rgba);
}

bool StudioApp::pollWorker() {
    bool changed = false;
    for (auto& m : worker_->takeMessages()) {
        addMessage(m);
        changed = true;
    }
    auto r = worker_->take();
    if (!r || r->id < sceneFirstId_) return changed; // none, or a frame of the previous scene
    if (!r->ok) {
        error = r->error;
        addMessage("frame " + std::to_string(r->id) + " failed: " + r->error);
        return true;
    }
    frame_ = std::move(r);
    const bool withThumbnails = !frame_->thumbnails.empty();
    if (withThumbnails) {
        thumbnails_.resize(frame_->thumbnails.size());
        for (size_t i = 0; i < thumbnails_.size(); ++i) {
            const Thumbnail& t = frame_->thumbnails[i];
            ThumbnailTexture& tt = thumbnails_[i];
            tt.name = t.name;
            tt.note = t.note;
            if (!tt.texture) tt.texture = std::make_unique<GlTexture>();
            if (t.display.width > 0) tt.texture->upload(t.display.width, t.display.height, t.display.rgba);
        }
        frame_->thumbnails.clear(); // uploaded; the frame keeps only what panels read
    }
    // A further refinement step of the same view has the same ids: keep the node image.
    if (!frame_->continued || pixelNodes_.size() != frame_->ids.pixelCount())
        pixelNodes_ = paintNodeImage(*scene_, frame_->ids, INT_MAX);
    paintLevel_ = dominantLevel(frame_->stats.levels);
    const int h = highlighted_;
    highlighted_ = -2; // force the upload
    setHighlight(h, highlightDescendants_);
    const Progress& p = frame_->stats.progress;
    char line[200];
    std::snprintf(line, sizeof line, "frame %llu %dx%d %.1f ms %s refine %d/%d err %.5f%s%s",
                  static_cast<unsigned long long>(frame_->id), frame_->display.width, frame_->display.height,
                  frame_->renderMs, frame_->viewAov.c_str(), p.frames, p.maxFrames, p.blurredError,
                  p.converged ? " converged" : "", withThumbnails ? " thumbnails" : "");
    std::printf("studio: %s\n", line);
    std::fflush(stdout);
    return true;
}

void StudioApp::submitIfChanged() {
    if (viewportWidth <= 0 || viewportHeight <= 0) return; // minimised or too small
    // ImGui settles window sizes over its first frames, and a resize drags through many
    // sizes: request only sizes that held for two frames. The first request frames the scene
    // for the viewport's real aspect.
    const bool stable = viewportWidth == lastViewportW_ && viewportHeight == lastViewportH_;
    lastViewportW_ = viewportWidth;
    lastViewportH_ = viewportHeight;
    if (!stable) {
        framesToDraw_ = std::max(framesToDraw_, 1); // the next frame sees whether it held
        return;
    }
    if (!framed_) {
        camera_->reset(double(viewportWidth) / double(viewportHeight));
        framed_ = true;
    }
    // A moving camera (changed within kRestSeconds) gets previews (preview.* parameters); the
    // first view and a resting camera full quality and refinement.
    const CameraKey cam{camera_->viewDir(), camera_->up(), camera_->pan(), camera_->orbitDistance()};
    if (lastCamera_ && !(*lastCamera_ == cam)) lastCameraMove_ = now();
    lastCamera_ = cam;
    const bool preview = settings_.previewEnabled && now() - lastCameraMove_ < kRestSeconds;
    int w = std::max(1, int(viewportWidth * renderScale));
    int h = std::max(1, int(viewportHeight * renderScale));
    if (preview) {
        w = previewExtent(settings_, w);
        h = previewExtent(settings_, h);
    }
    Submitted now{settingsVersion_, cam.viewDir, cam.up, cam.pan, cam.distance, w, h, viewAov, deviceSpec,
                  progressive.maxFrames, progressive.tolerance, thumbnailsWanted, preview};
    if (now == submitted_) return;
    RenderRequest r;
    r.settings = preview ? movingCameraSettings(settings_) : settings_;
    try {
        r.camera = camera_->camera(w, h);
    } catch (const std::exception& e) {
        error = e.what();
        submitted_ = now;
        return;
    }
    r.width = w;
    r.height = h;
    r.viewAov = viewAov;
    r.device = deviceSpec;
    r.progressive = progressive;
    if (preview) r.progressive.maxFrames = 1; // a preview is replaced, never refined
    r.thumbnailWidth = thumbnailsWanted ? kThumbnailWidth : 0;
    lastSubmittedId_ = worker_->submit(std::move(r));
    submitted_ = now;
}

// ---- autosave / recovery -----------------------------------------------------------------

void StudioApp::autosave() {
    if (options_.frames > 0) return;
    const double t = now();
    if (t - lastAutosave_ < 5.0) return;
    lastAutosave_ = t;
    const auto path = configDir_ / "recovery.json";
    std::error_code ec;
    if (!dirty()) {
        if (!autosavedJson_.empty()) std::filesystem::remove(path, ec);
        autosavedJson_.clear();
        return;
    }
    const std::string json = presetToJson(settings_);
    if (json == autosavedJson_) return;
    try {
        std::filesystem::create_directories(configDir_);
        savePreset(path, settings_);
        autosavedJson_ = json;
    } catch (const std::exception& e) {
        error = std::string("autosave: ") + e.what();
    }
}

double StudioApp::nextDeadline() const {
    double d = std::numeric_limits<double>::infinity();
    // A preview is on screen: the resting view (full size, refined) is due kRestSeconds after
    // the camera last moved (submitIfChanged).
    if (submitted_.preview && viewportWidth > 0 && viewportHeight > 0)
        d = std::min(d, lastCameraMove_ + kRestSeconds);
    // A scene loads in the background (std::async has no completion callback): look again.
    if (!loadingSpec_.empty()) d = std::min(d, now() + 0.1);
    // autosave() has something to write (unsaved changes not yet autosaved) or to remove.
    if (options_.frames == 0) {
        const bool pending = dirty() ? presetToJson(settings_) != autosavedJson_ : !autosavedJson_.empty();
        if (pending) d = std::min(d, lastAutosave_ + 5.0);
    }
    // A text field has the focus: its cursor blinks (ImGui: 0.8 s on, 0.4 s off).
    if (ImGui::GetIO().WantTextInput) d = std::min(d, now() + 0.4);
    return d;
}

// ---- window ------------------------------------------------------------------------------

void StudioApp::noteInput() {
    settleUntil_ = now() + kSettleSeconds;
}

// Every kind of input and window event marks the UI as settling (ImGui's own callbacks chain
// to the ones installed before it: key, char, mouse button, scroll, focus, cursor enter).
void StudioApp::installInputCallbacks(GLFWwindow* w) {
    static const auto note = [](GLFWwindow* win) {
        if (auto* app = static_cast<StudioApp*>(glfwGetWindowUserPointer(win))) app->noteInput();
    };
    glfwSetCharCallback(w, [](GLFWwindow* win, unsigned int) { note(win); });
    glfwSetMouseButtonCallback(w, [](GLFWwindow* win, int, int, int) { note(win); });
    glfwSetScrollCallback(w, [](GLFWwindow* win, double, double) { note(win); });
    glfwSetCursorPosCallback(w, [](GLFWwindow* win, double, double) { note(win); });
    glfwSetCursorEnterCallback(w, [](GLFWwindow* win, int) { note(win); });
    glfwSetWindowFocusCallback(w, [](GLFWwindow* win, int) { note(win); });
    glfwSetWindowSizeCallback(w, [](GLFWwindow* win, int, int) { note(win); });
    glfwSetFramebufferSizeCallback(w, [](GLFWwindow* win, int, int) { note(win); });
    glfwSetWindowRefreshCallback(w, [](GLFWwindow* win) { note(win); });
    glfwSetWindowIconifyCallback(w, [](GLFWwindow* win, int) { note(win); });
    glfwSetWindowCloseCallback(w, [](GLFWwindow* win) { note(win); });
    glfwSetDropCallback(w, [](GLFWwindow* win, int, const char**) { note(win); });
}

void StudioApp::initWindow() {
    glfwSetErrorCallback(glfwErrorCallback);
    if (!glfwInit())
        throw std::runtime_error("cannot initialise GLFW (is DISPLAY set? run under xvfb-run for tests)");
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    window_ = glfwCreateWindow(options_.width, options_.height, "semshade studio", nullptr, nullptr);
    if (!window_) {
        glfwTerminate();
        throw std::runtime_error("cannot open a window with OpenGL 3.3 core");
    }
    glfwMakeContextCurrent(window_);
    glfwSwapInterval(0); // the loop paces itself (Xvfb has no vsync)

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    if (options_.noIni) {
        io.IniFilename = nullptr;
    } else {
        // Layout lives in the user's config dir, never in the working directory.
        std::error_code ec;
        std::filesystem::create_directories(configDir_, ec);
        iniPath_ = (configDir_ / "studio-imgui.ini").string();
        io.IniFilename = ec ? nullptr : iniPath_.c_str();
    }
    ImGui::StyleColorsDark();
    ImGui::GetStyle().WindowRounding = 0.0f;
    // Ours first: ImGui's backend chains to callbacks installed before it.
    glfwSetWindowUserPointer(window_, this);
    glfwSetKeyCallback(window_, &StudioApp::keyCallback);
    installInputCallbacks(window_);
    ImGui_ImplGlfw_InitForOpenGL(window_, true);
    ImGui_ImplOpenGL3_Init("#version 330 core");
    updateTitle();
}

void StudioApp::shutdownWindow() {
    if (!window_) return;
    worker_.reset(); // joins before the GL context goes
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    viewTexture_.release();
    for (auto& t : thumbnails_)
        if (t.texture) t.texture->release();
    glfwDestroyWindow(window_);
    glfwTerminate();
    window_ = nullptr;
}

void StudioApp::keyCallback(GLFWwindow* w, int key, int /*scancode*/, int action, int mods) {
    auto* app = static_cast<StudioApp*>(glfwGetWindowUserPointer(w));
    if (!app) return;
    app->noteInput();
    if (action == GLFW_PRESS || action == GLFW_REPEAT) app->keyPresses_.push_back({key, mods});
}

void StudioApp::handleShortcuts() {
    const std::vector<KeyPress> presses = std::exchange(keyPresses_, {});
    enterPressed_ = false;
    for (const KeyPress& k : presses)
        enterPressed_ |= k.key == GLFW_KEY_ENTER || k.key == GLFW_KEY_KP_ENTER;
    ImGuiIO& io = ImGui::GetIO();
    if (ImGui::IsPopupOpen(nullptr, ImGuiPopupFlags_AnyPopupId)) return; // a dialog has the keys
    // Ctrl+Q quits from a text field too: no text field uses it, and WantTextInput is a frame
    // old, so the first key after a dialog closed would otherwise be lost (quitting still
    // asks before unsaved changes are discarded).
    for (const KeyPress& k : presses)
        if (k.key == GLFW_KEY_Q && (k.mods & GLFW_MOD_CONTROL) != 0) glfwSetWindowShouldClose(window_, GLFW_TRUE);
    if (io.WantTextInput) return;
    for (const KeyPress& k : presses) {
        const bool ctrl = (k.mods & GLFW_MOD_CONTROL) != 0, shift = (k.mods & GLFW_MOD_SHIFT) != 0;
        if (ctrl) {
            if (k.key == GLFW_KEY_Z) shift ? redo() : undo();
            if (k.key == GLFW_KEY_Y) redo();
            if (k.key == GLFW_KEY_S && !shift) save();
            if (k.key == GLFW_KEY_S && shift) {
                openSaveAs();
            }
            continue;
        }
        // Arrows orbit 5 degrees, as a drag in the arrow's direction would.
        const double step = glm::radians(5.0);
        switch (k.key) {
        case GLFW_KEY_P:
            mode = mode == ViewportMode::Paint ? ViewportMode::Navigate : ViewportMode::Paint;
            break;
        case GLFW_KEY_R:
            camera_->reset(double(std::max(viewportWidth, 1)) / std::max(viewportHeight, 1));
            break;
        case GLFW_KEY_LEFT:
            camera_->orbitPixels(-1.0, 0.0, step);
            break;
        case GLFW_KEY_RIGHT:
            camera_->orbitPixels(1.0, 0.0, step);
            break;
        case GLFW_KEY_UP:
            camera_->orbitPixels(0.0, -1.0, step);
            break;
        case GLFW_KEY_DOWN:
            camera_->orbitPixels(0.0, 1.0, step);
            break;
        case GLFW_KEY_EQUAL:
        case GLFW_KEY_KP_ADD:
            camera_->zoom(1.0);
            break;
        case GLFW_KEY_MINUS:
        case GLFW_KEY_KP_SUBTRACT:
            camera_->zoom(-1.0);
            break;
        case GLFW_KEY_ESCAPE:
            selectedNode = -1;
            break;
        default:
            break;
        }
    }
}

void StudioApp::drawModals() {
    if (confirmOpen_) {
        ImGui::OpenPopup("Discard unsaved changes?");
        confirmOpen_ = false;
    }
    if (ImGui::BeginPopupModal("Discard unsaved changes?", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        ImGui::Text("The preset has unsaved changes. %s anyway?", confirmWhat_.c_str());
        if (ImGui::Button("Save first")) {
            save();
            if (!dirty() && confirmAction_) confirmAction_();
            confirmAction_ = nullptr;
            quitRequested_ = false;
            ImGui::CloseCurrentPopup();
        }
        ImGui::SameLine();
        if (ImGui::Button("Discard changes")) {
            if (confirmAction_) confirmAction_();
            confirmAction_ = nullptr;
            ImGui::CloseCurrentPopup();
        }
        ImGui::SameLine();
        if (ImGui::Button("Cancel")) {
            confirmAction_ = nullptr;
            quitRequested_ = false;
            ImGui::CloseCurrentPopup();
        }
        ImGui::EndPopup();
    }
    if (recoveryText_ && !recoveryOffered_) {
        ImGui::OpenPopup("Recover unsaved changes?");
        recoveryOffered_ = true;
    }
    if (ImGui::BeginPopupModal("Recover unsaved changes?", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        ImGui::TextUnformatted("A previous session ended with unsaved preset changes.");
        ImGui::TextDisabled("%s", (configDir_ / "recovery.json").string().c_str());
        std::error_code ec;
        if (ImGui::Button("Recover")) {
            try {
                const Settings s = parsePreset(*recoveryText_, (configDir_ / "recovery.json").string());
                if (applyEdit("recover autosave", s)) addMessage("recovered unsaved changes");
            } catch (const std::exception& e) {
                error = e.what();
            }
            recoveryText_.reset();
            ImGui::CloseCurrentPopup();
        }
        ImGui::SameLine();
        if (ImGui::Button("Discard")) {
            std::filesystem::remove(configDir_ / "recovery.json", ec);
            recoveryText_.reset();
            ImGui::CloseCurrentPopup();
        }
        ImGui::EndPopup();
    }
    if (saveAsOpen) {
        ImGui::OpenPopup("Save preset as");
        saveAsOpen = false;
    }
    if (ImGui::BeginPopupModal("Save preset as", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        ImGui::Text("File (a bare name goes into %s):", userPresetDir().c_str());
        ImGui::SetNextItemWidth(480);
        if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
        char buf[1024];
        std::snprintf(buf, sizeof buf, "%s", saveAsPath.c_str());
        const bool enter =
            ImGui::InputText("##saveas", buf, sizeof buf, ImGuiInputTextFlags_EnterReturnsTrue);
        saveAsPath = buf;
        if (ImGui::Button("Save") || enter || enterPressed_) {
            std::filesystem::path p = saveAsPath;
            if (!p.has_parent_path()) p = userPresetDir() / p;
            if (p.extension().empty()) p += ".json";
            if (savePresetTo(p)) ImGui::CloseCurrentPopup();
        }
        ImGui::SameLine();
        if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
        ImGui::EndPopup();
    }
}

void StudioApp::layoutAndDraw() {
    const ImVec2 ds = ImGui::GetIO().DisplaySize;
    const float W = std::max(ds.x, 1.0f), H = std::max(ds.y, 1.0f);
    // Fixed columns (deterministic for scripted tests): hierarchy + presets | viewport +
    // inspector | parameters + timing. Side columns shrink on small windows.
    thumbnailsWanted = false; // the grid sets it while it is shown
    const float left = std::min(340.0f, W * 0.22f), right = std::min(420.0f, W * 0.26f);
    const float centre = std::max(W - left - right, 1.0f);
    const float strip = std::min(210.0f, H * 0.25f);
    const ImGuiWindowFlags fixed =
        ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse;
    const auto place = [](float x, float y, float w, float h) {
        ImGui::SetNextWindowPos(ImVec2(x, y), ImGuiCond_Always);
        ImGui::SetNextWindowSize(ImVec2(std::max(w, 1.0f), std::max(h, 1.0f)), ImGuiCond_Always);
    };
    place(0, 0, left, H * 0.58f);
    if (ImGui::Begin("Hierarchy", nullptr, fixed)) drawHierarchyPanel(*this);
    ImGui::End();
    place(0, H * 0.58f, left, H * 0.42f);
    if (ImGui::Begin("Presets", nullptr, fixed)) drawPresetsPanel(*this);
    ImGui::End();
    place(left, 0, centre, H - strip);
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(4, 4));
    if (ImGui::Begin("Viewport", nullptr,
                     fixed | ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse))
        drawViewportPanel(*this);
    else
        viewportWidth = viewportHeight = 0;
    ImGui::End();
    ImGui::PopStyleVar();
    place(left, H - strip, centre, strip);
    if (ImGui::Begin("Inspector", nullptr, fixed)) {
        if (ImGui::BeginTabBar("##strip")) {
            if (ImGui::BeginTabItem("Buffers")) {
                drawInspectorPanel(*this);
                ImGui::EndTabItem();
            }
            if (ImGui::BeginTabItem("Thumbnails")) {
                drawThumbnailsPanel(*this);
                ImGui::EndTabItem();
            }
            if (ImGui::BeginTabItem("Views")) {
                drawViewsPanel(*this);
                ImGui::EndTabItem();
            }
            if (ImGui::BeginTabItem("Scene")) {
                drawScenePanel(*this);
                ImGui::EndTabItem();
            }
            if (ImGui::BeginTabItem("Export")) {
                drawExportPanel(*this);
                ImGui::EndTabItem();
            }
            ImGui::EndTabBar();
        }
    }
    ImGui::End();
    place(W - right, 0, right, H * 0.62f);
    if (ImGui::Begin("Parameters", nullptr, fixed)) drawParametersPanel(*this);
    ImGui::End();
    place(W - right, H * 0.62f, right, H * 0.38f);
    if (ImGui::Begin("Timing", nullptr, fixed)) drawTimingPanel(*this);
    ImGui::End();
    drawModals();
}

bool StudioApp::takeScreenshot(const std::string& path, int w, int h) {
    try {
        io::Image img;
        img.width = w;
        img.height = h;
        img.channels = {"R", "G", "B"};
        img.floats = readBackBuffer(w, h);
        io::writeImage(path, img);
        addMessage("screenshot " + path);
        return true;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "semshade-studio: error: screenshot: %s\n", e.what());
        return false;
    }
}

int StudioApp::run() {
    initWindow();
    worker_ = std::make_unique<RenderWorker>(scene_, deviceSpec, [this] {
        workerWoke_ = true;
        glfwPostEmptyEvent();
    });

    long uiFrames = 0;
    bool screenshotNow = false;
    int status = 0;
    const double start = now();
    double lastFrame = start;   // when the last UI frame began
    bool lastFrameLive = false; // it was drawn at the full rate
    bool wasBusy = false;
    settleUntil_ = start + kSettleSeconds; // the first frames lay the window out
    // Full rate (~60 frames/s) while the worker renders, a button is held, a scripted run
    // counts frames or input just arrived (ImGui 1.86 needs frames between two clicks to see a
    // double-click); otherwise a frame only for a change, and none while nothing changes.
    const auto live = [&] {
        const ImGuiIO& io = ImGui::GetIO();
        return options_.frames > 0 || worker_->busy() || io.MouseDown[0] || io.MouseDown[1] ||
               io.MouseDown[2] || now() < settleUntil_;
    };
    while (true) {
        const bool iconified = glfwGetWindowAttrib(window_, GLFW_ICONIFIED) != 0;
        const bool liveBefore = !iconified && live();
        double deadline = std::numeric_limits<double>::infinity();
        if (iconified) {
            glfwWaitEvents(); // nothing is drawn; restoring the window is an event
        } else if (liveBefore) {
            const double wait = lastFrame + 1.0 / 60.0 - now();
            if (wait > 0.0)
                glfwWaitEventsTimeout(wait);
            else
                glfwPollEvents();
        } else if (framesToDraw_ > 0) {
            glfwPollEvents();
        } else {
            // Idle: sleep until input, the worker's wake-up (glfwPostEmptyEvent) or the next
            // deadline; with none due, until an event. A deadline that a frame did not clear
            // is never chased faster than the full rate.
            deadline = std::max(nextDeadline(), lastFrame + 1.0 / 60.0);
            const double wait = deadline - now();
            if (std::isinf(deadline))
                glfwWaitEvents();
            else if (wait > 0.0)
                glfwWaitEventsTimeout(wait);
            else
                glfwPollEvents();
        }
        const double t = now();

        if (glfwWindowShouldClose(window_)) {
            if (options_.frames > 0 || !dirty() || quitRequested_) break;
            glfwSetWindowShouldClose(window_, GLFW_FALSE);
            quitRequested_ = true;
            confirmDiscard("Quit", [this] { glfwSetWindowShouldClose(window_, GLFW_TRUE); });
        }
        bool changed = pollWorker();
        changed |= pollSceneLoad();
        changed |= workerWoke_.exchange(false); // device ready, an export done, a frame dropped
        const bool busy = worker_->busy();
        changed |= busy != wasBusy;
        wasBusy = busy;
        // ImGui settles new content's sizes over two frames.
        if (changed) framesToDraw_ = std::max(framesToDraw_, 2);
        if (glfwGetWindowAttrib(window_, GLFW_ICONIFIED)) continue; // minimised: nothing to draw
        const bool liveNow = live();
        if (!liveNow && framesToDraw_ == 0 && t < deadline) continue; // nothing changed: no frame
        if (framesToDraw_ > 0) --framesToDraw_;
        if (busy && lastFrameLive) {
            busyTime_ += t - lastFrame;
            ++busyFrames_;
        }
        if (lastFrameLive && t > lastFrame) uiFps = 0.9 * uiFps + 0.1 / std::max(t - lastFrame, 1e-4);
        lastFrame = t;
        lastFrameLive = liveNow;

        ImGui_ImplOpenGL3_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
        handleShortcuts();
        layoutAndDraw();
        submitIfChanged();
        autosave();
        ImGui::Render();
        int fbw = 0, fbh = 0;
        glfwGetFramebufferSize(window_, &fbw, &fbh);
        if (fbw > 0 && fbh > 0) {
            glViewport(0, 0, fbw, fbh);
            glClearColor(0.08f, 0.08f, 0.09f, 1.0f);
            glClear(GL_COLOR_BUFFER_BIT);
            ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
            if (screenshotNow) {
                if (!options_.screenshot.empty() && !takeScreenshot(options_.screenshot, fbw, fbh))
                    status = 1;
                break;
            }
            glfwSwapBuffers(window_);
        }
        ++uiFrames;

        if (options_.frames > 0) {
            // Scripted runs: exit once N frames ran and the newest request is on screen.
            if (worker_->deviceFailed()) {
                std::fprintf(stderr, "semshade-studio: error: no OpenCL device: %s\n",
                             worker_->deviceStatus().c_str());
                status = 1;
                if (!options_.screenshot.empty())
                    screenshotNow = true;
                else
                    break;
            }
            // (A window too small for a viewport has nothing to wait for.)
            const bool noViewport = viewportWidth <= 0 || viewportHeight <= 0;
            const bool shown = noViewport || (frame_ && frame_->id == lastSubmittedId_ && worker_->idle());
            if (uiFrames >= options_.frames && shown) screenshotNow = true;
            if (now() - start > 600.0) {
                std::fprintf(stderr, "semshade-studio: error: no frame within 600 s\n");
                status = 1;
                break;
            }
        }
    }
    if (busyFrames_ > 0 && busyTime_ > 0.0)
        std::printf("studio: ui %.1f frames/s while rendering (%ld frames in %.2f s)\n",
                    double(busyFrames_) / busyTime_, busyFrames_, busyTime_);
    // A clean exit (saved, or changes discarded on purpose) leaves nothing to recover; only a
    // crash leaves the autosave behind.
    if (options_.frames == 0) {
        std::error_code ec;
        std::filesystem::remove(configDir_ / "recovery.json", ec);
    }
    std::fflush(stdout);
    shutdownWindow();
    return status;
}

} // namespace semshade::studio
