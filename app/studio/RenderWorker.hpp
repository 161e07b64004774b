// Renders off the UI thread. The worker thread owns everything OpenCL (device list, context,
// Renderer); the UI submits requests and picks up finished frames without ever blocking.
// View requests are latest-wins (a request that arrives while one renders replaces any
// pending one); exports are queued and never dropped. While nothing new arrives, the worker
// keeps refining the last view (Renderer::refine) and publishes each step, until it converges;
// then it sleeps.
#pragma once

#include "AovDisplay.hpp"
#include "cl/Context.hpp"
#include "io/Image.hpp"
#include "preset/Settings.hpp"
#include "render/Camera.hpp"
#include "render/Renderer.hpp"
#include "scene/Scene.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace semshade::studio {

struct RenderRequest {
    Settings settings;
    Camera camera;
    int width = 0, height = 0;
    std::string viewAov = "final"; ///< buffer shown in the viewport (raw + display colours)
    std::string device;            ///< cl::selectDevice spec; a change rebuilds the context
    /// Progressive refinement; maxFrames 1 renders one frame (frameIndex 0) and stops.
    ProgressiveOptions progressive;
    /// Every buffer as a small display image (the inspector's Fig. 4 grid), this wide.
    int thumbnailWidth = 0; ///< 0: none
};

struct Thumbnail {
    std::string name;     ///< Renderer::aovNames() entry
    DisplayImage display; ///< empty when the buffer could not be read (note says why)
    std::string note;
};

struct ExportRequest {
    RenderRequest view;
    std::filesystem::path base;    ///< BASE.png / BASE.exr / BASE.NAME.exr
    bool png = true, exr = false;  ///< display image as PNG, linear composite as EXR
    std::vector<std::string> aovs; ///< further buffers, each as BASE.NAME.exr
};

struct RenderResult {
    uint64_t id = 0; ///< the request's number (submit's return value)
    bool ok = false;
    std::string error;
    FrameStats stats;
    std::string viewAov;
    io::Image view;       ///< raw values of viewAov (the probe reads these)
    DisplayImage display; ///< viewAov in display colours
    io::Image ids;        ///< "id" (instance, atom): paint mode maps pixels to compartments
    io::Image region;     ///< "region" at level k
    Camera camera;
    double renderMs = 0.0;  ///< wall time of render + readback
    bool continued = false; ///< a further refinement step of an earlier request (same id)
    std::vector<std::string> unknownRegionPaths;
    std::vector<Thumbnail>
        thumbnails; ///< with RenderRequest::thumbnailWidth, every buffer in aovNames() order
};

class RenderWorker {
  public:
    /// Starts the thread; it lists devices and builds the context for `deviceSpec` at once
    /// (so kernel builds overlap with the UI's start). `wake` is called from the worker thread
    /// whenever something is ready (glfwPostEmptyEvent). `yieldToUi`: the worker thread (and
    /// the OpenCL threads it starts) run at nice 19 so the UI stays responsive; tests turn it
    /// off, as on a loaded machine nice 19 starves the worker for minutes.
    RenderWorker(std::shared_ptr<const Scene> scene, std::string deviceSpec, std::function<void()> wake,
                 bool yieldToUi = true);
    ~RenderWorker();
    RenderWorker(const RenderWorker&) = delete;
    RenderWorker& operator=(const RenderWorker&) = delete;

    /// Renders `scene` from the next request on (keeps the OpenCL context, drops pending and
    /// refining views of the old scene; a frame of the old scene in flight still arrives:
    /// callers ignore results numbered below the first request they made afterwards).
    void setScene(std::shared_ptr<const Scene> scene);

    /// Replaces any pending view request; returns its number.
    uint64_t submit(RenderRequest r);
    void submitExport(ExportRequest e);

    /// The newest finished view frame not yet taken.
    std::optional<RenderResult> take();
    /// Messages of finished exports ("wrote x.png", or the error), oldest first.
    std::vector<std::string> takeMessages();

    bool busy() const { return busy_.load(); }
    /// Seconds the current job has been running (0 when idle).
    double busySeconds() const;
    /// Whether nothing is pending, running or still refining.
    bool idle() const;
    /// "starting", "ready", or the device error ("no OpenCL platform ..."): shown instead of
    /// a viewport when no device works.
    std::string deviceStatus() const;
    std::string deviceName() const;
    bool deviceFailed() const { return deviceFailed_.load(); }
    /// "index: platform | device" of every device (empty until listed).
    std::vector<std::string> devices() const;

  private:
    void run();
    bool ensureContext(const std::string& spec);
    RenderResult renderView(const RenderRequest& r, uint64_t id, bool continuing);
    std::vector<std::string> runExport(const ExportRequest& e);

    std::shared_ptr<const Scene> scene_;     ///< worker thread only
    std::shared_ptr<const Scene> nextScene_; ///< guarded by mutex_: setScene's, taken by the worker
    std::function<void()> wake_;

    mutable std::mutex mutex_;
    std::condition_variable cv_;
    bool stop_ = false;
    std::optional<std::pair<uint64_t, RenderRequest>> pending_;
    std::optional<std::pair<uint64_t, RenderRequest>> refining_; ///< the shown view, not yet converged
    std::deque<ExportRequest> exports_;
    std::optional<RenderResult> finished_;
    std::vector<std::string> messages_;
    uint64_t nextId_ = 1;
    std::string deviceStatus_ = "starting OpenCL";
    std::string deviceName_;
    std::vector<std::string> devices_;
    std::string initialSpec_;
    bool yieldToUi_ = true;

    std::atomic<bool> busy_{false};
    std::atomic<bool> deviceFailed_{false};
    std::atomic<int64_t> busySinceNs_{0};

    // Worker-thread only.
    std::unique_ptr<cl::Context> ctx_;
    std::unique_ptr<Renderer> renderer_;
    std::string contextSpec_;

    std::thread thread_; // last: starts after every member above exists
};

} // namespace semshade::studio
