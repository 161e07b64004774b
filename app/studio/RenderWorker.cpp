#include "RenderWorker.hpp"

#include "cl/Device.hpp"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <exception>

namespace semshade::studio {
namespace {

int64_t nowNs() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

// The UI thread must stay responsive while a frame renders on the same two cores: the worker
// (and the OpenCL threads it creates, which inherit its nice value) yield to it.
void lowerThreadPriority() {
    const pid_t tid = pid_t(syscall(SYS_gettid));
    (void)setpriority(PRIO_PROCESS, id_t(tid), 8);
}

} // namespace

RenderWorker::RenderWorker(std::shared_ptr<const Scene> scene, std::string deviceSpec, std::function<void()> wake)
    : scene_(std::move(scene)), wake_(std::move(wake)), initialSpec_(std::move(deviceSpec)) {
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
    return !busy_.load() && !pending_ && exports_.empty();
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
    if (ctx_ && spec == contextSpec_) return true;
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

RenderResult RenderWorker::renderView(const RenderRequest& r, uint64_t id) {
    RenderResult res;
    res.id = id;
    res.viewAov = r.viewAov;
    res.camera = r.camera;
    const auto t0 = std::chrono::steady_clock::now();
    try {
        renderer_->setSettings(r.settings);
        res.unknownRegionPaths = renderer_->unknownRegionPaths();
        std::vector<std::string> aovs = {"id", "region"};
        if (r.viewAov != "final" && r.viewAov != "id" && r.viewAov != "region") aovs.push_back(r.viewAov);
        res.stats = renderer_->render(r.camera, FrameSize::of(r.width, r.height), aovs);
        res.ids = renderer_->readAov("id");
        res.region = renderer_->readAov("region");
        res.view = r.viewAov == "id" ? res.ids : r.viewAov == "region" ? res.region : renderer_->readAov(r.viewAov);
        res.display = toDisplay(r.viewAov, res.view);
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
        renderer_->render(r.camera, FrameSize::of(r.width, r.height), e.aovs);
        const auto write = [&](const std::filesystem::path& p, const std::string& aov) {
            io::writeImage(p, renderer_->readAov(aov));
            msgs.push_back("wrote " + p.string());
        };
        const std::string stem = e.base.filename().string();
        const auto sibling = [&](const std::string& suffix) {
            std::filesystem::path p = e.base;
            p.replace_filename(stem + suffix);
            return p;
        };
        if (e.png) write(sibling(".png"), "final");
        if (e.exr) write(sibling(".exr"), "composite");
        for (const auto& a : e.aovs) write(sibling("." + a + ".exr"), a);
    } catch (const std::exception& ex) {
        msgs.push_back(std::string("export failed: ") + ex.what());
    }
    return msgs;
}

void RenderWorker::run() {
    lowerThreadPriority();
    ensureContext(initialSpec_);
    if (wake_) wake_();
    for (;;) {
        std::optional<ExportRequest> job;
        std::optional<std::pair<uint64_t, RenderRequest>> view;
        {
            std::unique_lock lock(mutex_);
            cv_.wait(lock, [&] { return stop_ || pending_ || !exports_.empty(); });
            if (stop_) return;
            if (!exports_.empty()) {
                job = std::move(exports_.front());
                exports_.pop_front();
            } else {
                view = std::move(pending_);
                pending_.reset();
            }
            busySinceNs_ = nowNs();
            busy_ = true;
        }
        const std::string& spec = job ? job->view.device : view->second.device;
        const bool ready = ensureContext(spec);
        if (job) {
            auto msgs = ready ? runExport(*job) : std::vector<std::string>{"export failed: " + deviceStatus()};
            std::lock_guard lock(mutex_);
            for (auto& m : msgs) messages_.push_back(std::move(m));
        } else {
            RenderResult res;
            if (ready) {
                res = renderView(view->second, view->first);
            } else {
                res.id = view->first;
                res.error = deviceStatus();
            }
            std::lock_guard lock(mutex_);
            finished_ = std::move(res);
        }
        busy_ = false;
        if (wake_) wake_();
    }
}

} // namespace semshade::studio
