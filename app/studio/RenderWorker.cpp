// The render worker (RenderWorker.hpp): owns OpenCL, renders view requests and exports, refines at rest.
#include "RenderWorker.hpp"

#include "cl/Device.hpp"
#include "io/Image.hpp"
#include "workspace/FrameOutput.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace semshade::studio {
namespace {

int64_t nowNs() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

// The UI thread must stay responsive while a frame renders on the same two cores: the worker
// (and the OpenCL threads it creates, which inherit its nice value) yield to it; nice 19, as
// continuous refinement otherwise takes the UI below 16 frames/s on a loaded 2-core machine.
void lowerThreadPriority() {
    const pid_t tid = pid_t(syscall(SYS_gettid));
    (void)setpriority(PRIO_PROCESS, id_t(tid), 19);
}

} // namespace

RenderWorker::RenderWorker(std::shared_ptr<const Scene> scene, std::string deviceSpec,
                           std::function<void()> wake, bool yieldToUi)
    : scene_(std::move(scene)), wake_(std::move(wake)), initialSpec_(std::move(deviceSpec)),
      yieldToUi_(yieldToUi) {
    thread_ = std::thread([this] { run(); });
}

RenderWorker::~RenderWorker() {
    {
        std::lock_guard lock(mutex_);
        stop_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
}

void RenderWorker::setScene(std::shared_ptr<const Scene> scene) {
    {
        std::lock_guard lock(mutex_);
        nextScene_ = std::move(scene);
        pending_.reset();
        refining_.reset();
        finished_.reset();
    }
    cv_.notify_all();
}

uint64_t RenderWorker::submit(RenderRequest r) {
    uint64_t id = 0;
    {
        std::lock_guard lock(mutex_);
        id = nextId_++;
        pending_.emplace(id, std::move(r));
    }
    cv_.notify_all();
    return id;
}

void RenderWorker::submitExport(ExportRequest e) {
    {
        std::lock_guard lock(mutex_);
        exports_.push_back(std::move(e));
    }
    cv_.notify_all();
}

std::optional<RenderResult> RenderWorker::take() {
    std::lock_guard lock(mutex_);
    std::optional<RenderResult> r = std::move(finished_);
    finished_.reset();
    return r;
}

std::vector<std::string> RenderWorker::takeMessages() {
    std::lock_guard lock(mutex_);
    return std::exchange(messages_, {});
}

double RenderWorker::busySeconds() const {
    if (!busy_.load()) return 0.0;
    return double(nowNs() - busySinceNs_.load()) * 1e-9;
}

bool RenderWorker::idle() const {
    std::lock_guard lock(mutex_);
    return !busy_.load() && !pending_ && !refining_ && exports_.empty();
}

std::string RenderWorker::deviceStatus() const {
    std::lock_guard lock(mutex_);
    return deviceStatus_;
}

std::string RenderWorker::deviceName() const {
    std::lock_guard lock(mutex_);
    return deviceName_;
}

std::vector<std::string> RenderWorker::devices() const {
    std::lock_guard lock(mutex_);
    return devices_;
}

bool RenderWorker::ensureContext(const std::string& spec) {
    if (ctx_ && renderer_ && spec == contextSpec_) return true;
    renderer_.reset();
    ctx_.reset();
    try {
        {
            std::lock_guard lock(mutex_);
            deviceStatus_ = "starting OpenCL";
        }
        if (devices_.empty()) {
            std::vector<std::string> names;
            for (const auto& d : cl::listDevices())
                names.push_back(std::to_string(d.index) + ": " + d.platformName + " | " + d.name);
            std::lock_guard lock(mutex_);
            devices_ = names;
        }
        auto ctx = std::make_unique<cl::Context>(cl::selectDevice(spec));
        auto renderer = std::make_unique<Renderer>(*ctx, *scene_);
        const std::string name = ctx->device().platformName + " | " + ctx->device().name;
        ctx_ = std::move(ctx);
        renderer_ = std::move(renderer);
        contextSpec_ = spec;
        std::lock_guard lock(mutex_);
        deviceStatus_ = "ready";
        deviceName_ = name;
        deviceFailed_ = false;
        return true;
    } catch (const std::exception& e) {
        renderer_.reset();
        ctx_.reset();
        contextSpec_.clear();
        std::lock_guard lock(mutex_);
        deviceStatus_ = e.what();
        deviceFailed_ = true;
        return false;
    }
}

RenderResult RenderWorker::renderView(const RenderRequest& r, uint64_t id, bool continuing) {
    RenderResult res;
    res.id = id;
    res.viewAov = r.viewAov;
    res.camera = r.camera;
    const auto t0 = std::chrono::steady_clock::now();
    try {
        renderer_->setSettings(r.settings); // unchanged settings keep the running estimate
        if (continuing) res.continued = true;
        res.unknownRegionPaths = renderer_->unknownRegionPaths();
        std::vector<std::string> aovs = {"id", "region"};
        if (r.viewAov != "final" && r.viewAov != "id" && r.viewAov != "region") aovs.push_back(r.viewAov);
        if (r.thumbnailWidth > 0) aovs = Renderer::aovNames(); // every buffer: the Fig. 4 grid
        res.stats = renderer_->refine(r.camera, FrameSize::of(r.width, r.height), aovs, r.progressive);
        res.ids = renderer_->readAov("id");
        res.region = renderer_->readAov("region");
        res.view = r.viewAov == "id"       ? res.ids
                   : r.viewAov == "region" ? res.region
                                           : renderer_->readAov(r.viewAov);
        res.display = toDisplay(r.viewAov, res.view);
        for (const std::string& name :
             r.thumbnailWidth > 0 ? Renderer::aovNames() : std::vector<std::string>{}) {
            Thumbnail t;
            t.name = name;
            try {
                const io::Image full = name == "id"        ? res.ids
                                       : name == r.viewAov ? res.view
                                                           : renderer_->readAov(name);
                t.display = toDisplay(name, shrinkNearest(full, r.thumbnailWidth));
            } catch (const std::exception& e) {
                t.note = e.what();
            }
            res.thumbnails.push_back(std::move(t));
        }
        res.ok = true;
    } catch (const std::exception& e) {
        res.ok = false;
        res.error = e.what();
    }
    res.renderMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return res;
}

std::vector<std::string> RenderWorker::runExport(const ExportRequest& e) {
    std::vector<std::string> msgs;
    try {
        const RenderRequest& r = e.view;
        renderer_->setSettings(r.settings);
        // Exports are the converged estimate (or a single frame when refinement is off), all
        // of the export's files or none (workspace/FrameOutput.hpp).
        FrameJob job;
        job.camera = r.camera;
        job.size = FrameSize::of(r.width, r.height);
        job.aovs = e.aovs;
        job.progressive = r.progressive;
        job.files = framePlanForBase(e.base, e.png, e.exr, e.aovs);
        const FrameJobResult result = renderFrameToFiles(*renderer_, job);
        if (r.progressive.maxFrames > 1)
            msgs.push_back("export: " + std::to_string(result.stats.progress.frames) + " frames accumulated");
        for (const auto& p : result.written)
            msgs.push_back("wrote " + p.string());
    } catch (const std::exception& ex) {
        msgs.push_back(std::string("export failed: ") + ex.what());
    }
    return msgs;
}

void RenderWorker::run() {
    if (yieldToUi_) lowerThreadPriority();
    ensureContext(initialSpec_);
    if (wake_) wake_();
    for (;;) {
        std::optional<ExportRequest> job;
        std::optional<std::pair<uint64_t, RenderRequest>> view;
        bool continuing = false;
        bool sceneChanged = false;
        {
            std::unique_lock lock(mutex_);
            cv_.wait(lock, [&] { return stop_ || pending_ || refining_ || !exports_.empty(); });
            if (stop_) return;
            if (!exports_.empty()) {
                job = std::move(exports_.front());
                exports_.pop_front();
            } else if (pending_) {
                view = std::move(pending_);
                pending_.reset();
                refining_.reset();
            } else {
                view = std::move(refining_); // no new request: one more step of the shown view
                refining_.reset();
                continuing = true;
            }
            busySinceNs_ = nowNs();
            busy_ = true;
            if (nextScene_) {
                // A new scene: a new Renderer on the same context (kernels stay built).
                scene_ = std::move(nextScene_);
                nextScene_.reset();
                renderer_.reset();
                if (ctx_) sceneChanged = true;
            }
        }
        if (sceneChanged) {
            try {
                renderer_ = std::make_unique<Renderer>(*ctx_, *scene_);
            } catch (const std::exception&) {
                ctx_.reset(); // ensureContext builds context and renderer again and reports errors
                contextSpec_.clear();
            }
        }
        const std::string& spec = job ? job->view.device : view->second.device;
        const bool ready = ensureContext(spec);
        if (job) {
            auto msgs =
                ready ? runExport(*job) : std::vector<std::string>{"export failed: " + deviceStatus()};
            std::lock_guard lock(mutex_);
            for (auto& m : msgs)
                messages_.push_back(std::move(m));
        } else {
            RenderResult res;
            if (ready) {
                res = renderView(view->second, view->first, continuing);
            } else {
                res.id = view->first;
                res.error = deviceStatus();
            }
            std::lock_guard lock(mutex_);
            // Refine further unless converged or a newer request replaces this view anyway.
            if (res.ok && !res.stats.progress.converged && !pending_) refining_ = std::move(view);
            finished_ = std::move(res);
        }
        busy_ = false;
        if (wake_) wake_();
    }
}

} // namespace semshade::studio
