// The studio's render worker thread (app/studio/RenderWorker): a view request renders what a
// Renderer on the same device renders, the latest request wins, exports write their files,
// and a scene swap or the destructor during refinement neither hangs nor mixes scenes. The
// .ci/run TSan stage runs these (RenderWorker.*) under ThreadSanitizer.
#include "RenderWorker.hpp"
#include "TestDevice.hpp"
#include "io/Image.hpp"
#include "render/Camera.hpp"
#include "render/Renderer.hpp"
#include "scene/SceneSource.hpp"
#include "shared/gbuffer_types.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <gtest/gtest.h>
#include <mutex>
#include <unistd.h>

namespace semshade::studio {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// At nice 19 (the studio's setting) a loaded machine starves the worker for minutes.
constexpr bool kFullPriority = false;

std::string testDeviceSpec() {
    const char* spec = std::getenv("SEMSHADE_TEST_DEVICE");
    return spec && *spec ? spec : "Portable Computing Language";
}

// Counts the worker's wake() calls (made on the worker thread) so the test thread can wait
// for the next one instead of polling in a tight loop.
class Wakeups {
  public:
    std::function<void()> callback() {
        return [this] {
            std::lock_guard lock(mutex_);
            ++count_;
            cv_.notify_all();
        };
    }
    /// Waits until `done()` holds, re-checking after every wake-up; false after `timeout`.
    template <class Pred> bool waitFor(Pred done, std::chrono::seconds timeout = 300s) {
        const auto deadline = std::chrono::steady_clock::now() + timeout;
        for (;;) {
            std::unique_lock lock(mutex_);
            const int seen = count_;
            lock.unlock();
            if (done()) return true;
            lock.lock();
            if (!cv_.wait_until(lock, deadline, [&] { return count_ != seen; })) return done();
        }
    }

  private:
    std::mutex mutex_;
    std::condition_variable cv_;
    int count_ = 0;
};

RenderRequest viewRequest(const Scene& scene, int width, int height, int maxFrames) {
    RenderRequest r;
    CameraSpec spec;
    r.camera = makeCamera(scene, spec, width, height);
    r.width = width;
    r.height = height;
    r.device = testDeviceSpec();
    r.progressive.maxFrames = maxFrames;
    r.progressive.minFrames = std::min(maxFrames, 4);
    return r;
}

/// Takes results until the one numbered `id` arrives (earlier, replaced ones may come first).
std::optional<RenderResult> waitForResult(RenderWorker& worker, Wakeups& wakeups, uint64_t id) {
    std::optional<RenderResult> got;
    wakeups.waitFor([&] {
        if (auto r = worker.take(); r && r->id >= id) got = std::move(r);
        return got.has_value();
    });
    return got;
}

class RenderWorkerTest : public ::testing::Test {
  protected:
    std::shared_ptr<const Scene> scene = std::make_shared<const Scene>(makeSpheresScene(600, 3));
    Wakeups wakeups;
};

TEST_F(RenderWorkerTest, ViewMatchesADirectRender) {
    RenderWorker worker(scene, testDeviceSpec(), wakeups.callback(), kFullPriority);
    const RenderRequest request = viewRequest(*scene, 64, 48, 1);
    const uint64_t id = worker.submit(request);
    const auto result = waitForResult(worker, wakeups, id);
    ASSERT_TRUE(result.has_value()) << "no frame within the timeout";
    ASSERT_TRUE(result->ok) << result->error;
    EXPECT_EQ(result->id, id);
    EXPECT_EQ(worker.deviceStatus(), "ready");
    EXPECT_FALSE(worker.devices().empty());
    EXPECT_TRUE(result->stats.progress.converged); // maxFrames 1: one frame is the estimate

    // The same frame from a Renderer of our own on the test device, with nothing in between.
    Renderer direct(test::device(), *scene);
    direct.setSettings(request.settings);
    direct.refine(request.camera, FrameSize::of(64, 48), {"id", "region"}, request.progressive);
    const io::Image final = direct.readAov("final"), ids = direct.readAov("id");
    ASSERT_EQ(result->view.width, 64);
    ASSERT_EQ(result->view.height, 48);
    EXPECT_EQ(result->view.floats, final.floats);
    EXPECT_EQ(result->ids.uints, ids.uints);
    EXPECT_EQ(result->display.rgba.size(), size_t(64 * 48 * 4));
    // The camera frames the scene: some pixels hit an atom, some see the background.
    ASSERT_EQ(ids.channelCount(), 2); // instance, atom
    size_t hit = 0;
    for (size_t i = 0; i < ids.pixelCount(); ++i)
        hit += ids.uints[2 * i] != SEMSHADE_BACKGROUND;
    EXPECT_GT(hit, 0u);
    EXPECT_LT(hit, ids.pixelCount());
}

TEST_F(RenderWorkerTest, LatestRequestWins) {
    RenderWorker worker(scene, testDeviceSpec(), wakeups.callback(), kFullPriority);
    uint64_t last = 0;
    for (int i = 0; i < 6; ++i)
        last = worker.submit(viewRequest(*scene, 32 + 8 * i, 24, 1));
    ASSERT_TRUE(wakeups.waitFor([&] { return worker.idle(); }));
    // Whatever was rendered in between, the frame left to take is the last request's.
    const auto result = worker.take();
    ASSERT_TRUE(result.has_value());
    ASSERT_TRUE(result->ok) << result->error;
    EXPECT_EQ(result->id, last);
    EXPECT_EQ(result->view.width, 32 + 8 * 5);
    EXPECT_FALSE(worker.take().has_value()); // taken once
}

TEST_F(RenderWorkerTest, ExportWritesEveryFileOrReportsTheFailure) {
    const fs::path dir = fs::temp_directory_path() / ("semshade-worker-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    RenderWorker worker(scene, testDeviceSpec(), wakeups.callback(), kFullPriority);
    ExportRequest e;
    e.view = viewRequest(*scene, 40, 30, 1);
    e.base = dir / "shot";
    e.png = true;
    e.exr = true;
    e.aovs = {"depth"};
    worker.submitExport(e);
    ExportRequest broken = e;
    broken.base = dir / "missing-directory" / "shot";
    worker.submitExport(broken);

    std::vector<std::string> messages;
    ASSERT_TRUE(wakeups.waitFor([&] {
        for (auto& m : worker.takeMessages())
            messages.push_back(std::move(m));
        return messages.size() >= 4; // three "wrote" lines, then the failure
    }));
    ASSERT_EQ(messages.size(), 4u);
    EXPECT_EQ(messages[0], "wrote " + (dir / "shot.png").string());
    EXPECT_EQ(messages[2], "wrote " + (dir / "shot.depth.exr").string());
    EXPECT_EQ(messages[3].rfind("export failed: ", 0), 0u) << messages[3];
    const io::Image depth = io::readImage(dir / "shot.depth.exr");
    EXPECT_EQ(depth.width, 40);
    EXPECT_EQ(depth.height, 30);
    EXPECT_EQ(io::readImage(dir / "shot.png").width, 40);
    EXPECT_TRUE(fs::exists(dir / "shot.exr"));
    EXPECT_FALSE(fs::exists(dir / "missing-directory")); // nothing of the failed export
    fs::remove_all(dir);
}

TEST_F(RenderWorkerTest, SceneSwapAndShutdownWhileRefining) {
    auto worker = std::make_unique<RenderWorker>(scene, testDeviceSpec(), wakeups.callback(), kFullPriority);
    // Refinement keeps the worker busy frame after frame.
    const uint64_t first = worker->submit(viewRequest(*scene, 48, 36, 64));
    ASSERT_TRUE(waitForResult(*worker, wakeups, first).has_value());

    // A different scene: every frame numbered after the swap shows it.
    auto other = std::make_shared<const Scene>(makeSpheresScene(200, 7));
    worker->setScene(other);
    const RenderRequest request = viewRequest(*other, 48, 36, 64);
    const uint64_t second = worker->submit(request);
    const auto result = waitForResult(*worker, wakeups, second);
    ASSERT_TRUE(result.has_value());
    ASSERT_TRUE(result->ok) << result->error;
    Renderer direct(test::device(), *other);
    direct.setSettings(request.settings);
    direct.refine(request.camera, FrameSize::of(48, 36), {"id", "region"}, request.progressive);
    EXPECT_EQ(result->ids.uints, direct.readAov("id").uints);

    // Still refining (64 frames): the destructor stops and joins the thread.
    const auto t0 = std::chrono::steady_clock::now();
    worker.reset();
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 120s);
}

} // namespace
} // namespace semshade::studio
