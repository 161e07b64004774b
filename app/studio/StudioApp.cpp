// The studio (StudioApp.hpp): start-up, the document actions that need a dialog, the frames
// from the render worker and the requests to it, and the event-driven frame loop.
#include "StudioApp.hpp"

#include "preset/PresetLibrary.hpp"

#include <GLFW/glfw3.h>
#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>
#include <limits>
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

} // namespace

StudioApp::StudioApp(StudioOptions options) : options_(std::move(options)), ws_(options_.scene) {
    ws_.setViewAov(options_.view);
    ws_.setRenderScale(options_.renderScale);
    ws_.setDevice(options_.device);
    ProgressiveOptions progressive;
    progressive.maxFrames = options_.refineFrames;
    ws_.setProgressive(progressive);
    if (options_.paint) tools.mode = ViewportMode::Paint;
    configDir_ = userConfigDir();
    camera_ = std::make_unique<CameraController>(ws_.scene(),
                                                 double(options_.width) / std::max(options_.height, 1));
    if (!options_.preset.empty()) ws_.loadPresetArgument(options_.preset);
    // Scripted runs neither autosave nor offer a recovery file left by a session that crashed.
    if (options_.frames == 0) ws_.enableAutosave(configDir_ / "recovery.json");
}

StudioApp::~StudioApp() {
    shutdownWindow();
}

// ---- document actions with dialogs -------------------------------------------------------

void StudioApp::save() {
    const auto& path = ws_.presetPath();
    if (path.empty() || isShippedPreset(path)) {
        openSaveAs();
        return;
    }
    ws_.savePresetTo(path);
}

void StudioApp::openSaveAs() {
    saveAsOpen_ = true;
    // Next to the file being edited; a shipped or new preset gets a copy in the user's folder.
    const auto& path = ws_.presetPath();
    if (path.empty())
        saveAsPath_ = userPresetPath("untitled").string();
    else if (isShippedPreset(path))
        saveAsPath_ = userPresetPath(path.stem().string()).string();
    else
        saveAsPath_ = path.string();
}

void StudioApp::confirmDiscard(const std::string& what, std::function<void()> action) {
    if (!ws_.dirty()) {
        action();
        return;
    }
    confirmWhat_ = what;
    confirmAction_ = std::move(action);
    confirmOpen_ = true;
}

bool StudioApp::pollSceneLoad() {
    const bool wasLoading = !ws_.loadingScene().empty();
    if (!ws_.pollSceneLoad()) return wasLoading && ws_.loadingScene().empty(); // a failure shows too
    // Everything that points into the old scene goes; the document stays.
    worker_->setScene(ws_.sharedScene());
    camera_ = std::make_unique<CameraController>(ws_.scene(), double(std::max(viewportWidth_, 1)) /
                                                                  std::max(viewportHeight_, 1));
    framed_ = false;
    frame_.reset();
    pixelNodes_.clear();
    thumbnails_.clear();
    tools.selectedNode = highlighted_ = -1;
    tools.probeX = tools.probeY = -1;
    sceneFirstId_ = lastSubmittedId_ + 1;
    submitted_ = Submitted{};
    return true;
}

void StudioApp::updateTitle() {
    if (!window_) return;
    const auto& path = ws_.presetPath();
    const std::string name = path.empty() ? "untitled" : path.filename().string();
    const std::string title =
        "semshade studio - " + name + (ws_.dirty() ? " *" : "") + " - " + ws_.scene().name;
    if (title == title_) return;
    title_ = title;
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
    const Scene& scene = ws_.scene();
    std::vector<char> under(scene.nodes.size(), 0);
    for (size_t i = 0; i < under.size(); ++i) {
        if (withDescendants) {
            under[i] = int(i) == node || (scene.nodes[i].parent >= 0 && under[size_t(scene.nodes[i].parent)]);
        } else {
            under[i] = scene.ancestorAtDepth(int(i), paintLevel_) == node;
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
        ws_.journal().note(m);
        changed = true;
    }
    auto r = worker_->take();
    if (!r || r->id < sceneFirstId_) return changed; // none, or a frame of the previous scene
    if (!r->ok) {
        ws_.journal().fail(r->error);
        ws_.journal().note("frame " + std::to_string(r->id) + " failed: " + r->error);
        return true;
    }
    adoptFrame(std::move(*r));
    return true;
}

void StudioApp::adoptFrame(RenderResult r) {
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
        pixelNodes_ = paintNodeImage(ws_.scene(), frame_->ids, INT_MAX);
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
}

void StudioApp::submitIfChanged() {
    if (viewportWidth_ <= 0 || viewportHeight_ <= 0) return; // minimised or too small
    // ImGui settles window sizes over its first frames, and a resize drags through many
    // sizes: request only sizes that held for two frames. The first request frames the scene
    // for the viewport's real aspect.
    const bool stable = viewportWidth_ == lastViewportW_ && viewportHeight_ == lastViewportH_;
    lastViewportW_ = viewportWidth_;
    lastViewportH_ = viewportHeight_;
    if (!stable) {
        framesToDraw_ = std::max(framesToDraw_, 1); // the next frame sees whether it held
        return;
    }
    if (!framed_) {
        camera_->reset(double(viewportWidth_) / double(viewportHeight_));
        framed_ = true;
    }
    // A moving camera gets previews; the first view and a resting camera full quality and
    // refinement (workspace/PreviewPolicy.hpp).
    const CameraPose pose{camera_->viewDir(), camera_->up(), camera_->pan(), camera_->orbitDistance()};
    const double t = now();
    ws_.preview().observe(pose, t);
    const ViewOptions& view = ws_.view();
    const ViewDecision d = ws_.preview().decide(ws_.settings(), viewportWidth_, viewportHeight_,
                                                view.renderScale, view.progressive, t);
    const Submitted next{ws_.document().version(),
                         pose,
                         d.width,
                         d.height,
                         view.aov,
                         view.device,
                         view.progressive.maxFrames,
                         view.progressive.tolerance,
                         thumbnailsWanted_,
                         d.preview};
    if (next == submitted_) return;
    submitted_ = next;
    RenderRequest r;
    try {
        r.camera = camera_->camera(d.width, d.height);
    } catch (const std::exception& e) {
        ws_.journal().fail(e.what());
        return;
    }
    r.settings = d.settings;
    r.width = d.width;
    r.height = d.height;
    r.viewAov = view.aov;
    r.device = view.device;
    r.progressive = d.progressive;
    r.thumbnailWidth = thumbnailsWanted_ ? kThumbnailWidth : 0;
    lastSubmittedId_ = worker_->submit(std::move(r));
}

double StudioApp::nextDeadline() const {
    double d = std::numeric_limits<double>::infinity();
    // A preview is on screen: the resting view (full size, refined) is due once the camera rests.
    if (submitted_.preview && viewportWidth_ > 0 && viewportHeight_ > 0)
        d = std::min(d, ws_.preview().restsAt());
    // A scene loads in the background (std::async has no completion callback): look again.
    if (!ws_.loadingScene().empty()) d = std::min(d, now() + 0.1);
    d = std::min(d, ws_.nextTick()); // the autosave has something to write or remove
    // A text field has the focus: its cursor blinks (ImGui: 0.8 s on, 0.4 s off).
    if (ImGui::GetIO().WantTextInput) d = std::min(d, now() + 0.4);
    return d;
}

// ---- the frame loop ----------------------------------------------------------------------

// Full rate (~60 frames/s) while the worker renders, a button is held, a scripted run counts
// frames or input just arrived (ImGui 1.86 needs frames between two clicks to see a
// double-click); otherwise a frame only for a change, and none while nothing changes.
bool StudioApp::live() const {
    const ImGuiIO& io = ImGui::GetIO();
    return options_.frames > 0 || worker_->busy() || io.MouseDown[0] || io.MouseDown[1] || io.MouseDown[2] ||
           now() < settleUntil_;
}

double StudioApp::waitForEvents(double lastFrame) {
    const bool iconified = glfwGetWindowAttrib(window_, GLFW_ICONIFIED) != 0;
    if (iconified) {
        glfwWaitEvents(); // nothing is drawn; restoring the window is an event
        return std::numeric_limits<double>::infinity();
    }
    if (live()) {
        const double wait = lastFrame + 1.0 / 60.0 - now();
        wait > 0.0 ? glfwWaitEventsTimeout(wait) : glfwPollEvents();
        return std::numeric_limits<double>::infinity();
    }
    if (framesToDraw_ > 0) {
        glfwPollEvents();
        return std::numeric_limits<double>::infinity();
    }
    // Idle: sleep until input, the worker's wake-up (glfwPostEmptyEvent) or the next deadline;
    // with none due, until an event. A deadline that a frame did not clear is never chased
    // faster than the full rate.
    const double deadline = std::max(nextDeadline(), lastFrame + 1.0 / 60.0);
    const double wait = deadline - now();
    if (std::isinf(deadline))
        glfwWaitEvents();
    else if (wait > 0.0)
        glfwWaitEventsTimeout(wait);
    else
        glfwPollEvents();
    return deadline;
}

StudioApp::ScriptStep StudioApp::scriptedRunStep(long uiFrames, double start, int& status) {
    if (now() - start > 600.0) {
        std::fprintf(stderr, "semshade-studio: error: no frame within 600 s\n");
        status = 1;
        return ScriptStep::Stop;
    }
    if (worker_->deviceFailed()) {
        std::fprintf(stderr, "semshade-studio: error: no OpenCL device: %s\n",
                     worker_->deviceStatus().c_str());
        status = 1;
        return options_.screenshot.empty() ? ScriptStep::Stop : ScriptStep::Finish;
    }
    // (A window too small for a viewport has nothing to wait for.)
    const bool noViewport = viewportWidth_ <= 0 || viewportHeight_ <= 0;
    const bool shown = noViewport || (frame_ && frame_->id == lastSubmittedId_ && worker_->idle());
    return uiFrames >= options_.frames && shown ? ScriptStep::Finish : ScriptStep::Continue;
}

void StudioApp::drawUiFrame(bool screenshotNow, int& status, bool& stop) {
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    handleShortcuts();
    layoutAndDraw();
    submitIfChanged();
    ws_.tick(now());
    updateTitle();
    ImGui::Render();
    int fbw = 0, fbh = 0;
    glfwGetFramebufferSize(window_, &fbw, &fbh);
    if (fbw <= 0 || fbh <= 0) return;
    glViewport(0, 0, fbw, fbh);
    glClearColor(0.08f, 0.08f, 0.09f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    if (screenshotNow) {
        if (!options_.screenshot.empty() && !takeScreenshot(options_.screenshot, fbw, fbh)) status = 1;
        stop = true;
        return;
    }
    glfwSwapBuffers(window_);
}

int StudioApp::run() {
    initWindow();
    worker_ = std::make_unique<RenderWorker>(ws_.sharedScene(), ws_.view().device, [this] {
        workerWoke_ = true;
        glfwPostEmptyEvent();
    });
    long uiFrames = 0;
    bool screenshotNow = false, stop = false;
    int status = 0;
    const double start = now();
    double lastFrame = start;              // when the last UI frame began
    settleUntil_ = start + kSettleSeconds; // the first frames lay the window out
    while (!stop) {
        const double deadline = waitForEvents(lastFrame);
        const double t = now();
        if (glfwWindowShouldClose(window_)) {
            if (options_.frames > 0 || !ws_.dirty() || quitRequested_) break;
            glfwSetWindowShouldClose(window_, GLFW_FALSE);
            quitRequested_ = true;
            confirmDiscard("Quit", [this] { glfwSetWindowShouldClose(window_, GLFW_TRUE); });
        }
        bool changed = pollWorker();
        changed |= pollSceneLoad();
        changed |= workerWoke_.exchange(false); // device ready, an export done, a frame dropped
        const bool busy = worker_->busy();
        changed |= busy != wasBusy_;
        wasBusy_ = busy;
        // ImGui settles new content's sizes over two frames.
        if (changed) framesToDraw_ = std::max(framesToDraw_, 2);
        if (glfwGetWindowAttrib(window_, GLFW_ICONIFIED)) continue; // minimised: nothing to draw
        const bool liveNow = live();
        if (!liveNow && framesToDraw_ == 0 && t < deadline) continue; // nothing changed: no frame
        if (framesToDraw_ > 0) --framesToDraw_;
        if (busy && lastFrameLive_) {
            busyTime_ += t - lastFrame;
            ++busyFrames_;
        }
        if (lastFrameLive_ && t > lastFrame) uiFps_ = 0.9 * uiFps_ + 0.1 / std::max(t - lastFrame, 1e-4);
        lastFrame = t;
        lastFrameLive_ = liveNow;
        drawUiFrame(screenshotNow, status, stop);
        ++uiFrames;
        // Scripted runs: exit once N frames ran and the newest request is on screen, after
        // one more frame (with the screenshot, when asked for).
        if (!stop && options_.frames > 0) {
            const ScriptStep step = scriptedRunStep(uiFrames, start, status);
            if (step == ScriptStep::Stop) break;
            screenshotNow |= step == ScriptStep::Finish;
        }
    }
    if (busyFrames_ > 0 && busyTime_ > 0.0)
        std::printf("studio: ui %.1f frames/s while rendering (%ld frames in %.2f s)\n",
                    double(busyFrames_) / busyTime_, busyFrames_, busyTime_);
    // A clean exit (saved, or changes discarded on purpose) leaves nothing to recover; only a
    // crash leaves the autosave behind.
    if (options_.frames == 0) ws_.discardRecovery();
    std::fflush(stdout);
    shutdownWindow();
    return status;
}

} // namespace semshade::studio
