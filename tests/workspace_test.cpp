// The workspace layer without a window (core/workspace): settings validation naming the
// parameter, the document's undo/redo/dirty tracking, the atomic autosave, the preset search
// path's order, the moving-camera preview decisions, output naming, and render-until-converged
// writing a tiny builtin:sphere frame.
#include "TestDevice.hpp"
#include "io/Image.hpp"
#include "preset/Preset.hpp"
#include "render/Renderer.hpp"
#include "scene/SceneSource.hpp"
#include "workspace/Autosave.hpp"
#include "workspace/FrameOutput.hpp"
#include "workspace/PresetSearchPath.hpp"
#include "workspace/PreviewPolicy.hpp"
#include "workspace/SettingsDocument.hpp"
#include "workspace/SettingsValidation.hpp"
#include "workspace/Workspace.hpp"

#include <cmath>
#include <fcntl.h>
#include <fstream>
#include <gtest/gtest.h>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

namespace semshade {
namespace {
namespace fs = std::filesystem;

// A fresh folder for one test, removed afterwards.
struct TempDir {
    fs::path dir;
    explicit TempDir(const std::string& name) {
        dir = fs::temp_directory_path() / ("semshade-ws-" + name + "-" + std::to_string(::getpid()));
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    ~TempDir() { fs::remove_all(dir); }
};

std::string readText(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// The message validateParameters throws for `s` ("" when it accepts it).
std::string validationError(const Settings& s) {
    try {
        validateParameters(s);
        return {};
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
}

std::shared_ptr<const Scene> sphere() {
    return std::make_shared<const Scene>(makeSphereScene());
}

Settings withSamples(int n) {
    Settings s;
    s.samples = n;
    return s;
}

TEST(WorkspaceValidation, NamesTheParameterAndItsRange) {
    EXPECT_EQ(validationError(Settings{}), "");
    // occlusion.samples is an Int in [0, 256]: both ends accepted, one past refused.
    EXPECT_EQ(validationError(withSamples(256)), "");
    EXPECT_EQ(validationError(withSamples(0)), "");
    EXPECT_EQ(validationError(withSamples(257)), "occlusion.samples: 257 is outside [0, 256]");
    Settings dir;
    dir.key.direction = {0.0f, 0.0f, 0.0f};
    EXPECT_EQ(validationError(dir), "light.key.direction: direction must not be zero");
    Settings nan;
    nan.occlusionStrength = std::nanf("");
    EXPECT_NE(validationError(nan).find("occlusion.strength: "), std::string::npos) << validationError(nan);
    Settings thresholds;
    thresholds.thresholds = {1000.0f, 2000.0f};
    EXPECT_NE(validationError(thresholds).find("must be strictly descending"), std::string::npos)
        << validationError(thresholds);
}

TEST(WorkspaceValidation, RefusesWhatThePresetParserRefuses) {
    // Independent truth: the preset reader's own range checks. Every value it refuses in a
    // file, the direct validation refuses in memory, naming the same parameter.
    const std::pair<const char*, const char*> cases[] = {
        {R"({"version":1,"occlusion":{"samples":300}})", "occlusion.samples"},
        {R"({"version":1,"occlusion":{"strength":1.5}})", "occlusion.strength"},
        {R"({"version":1,"bounce":{"steps":0}})", "bounce.steps"}};
    for (const auto& [json, name] : cases) {
        EXPECT_THROW(parsePreset(json, "case"), std::invalid_argument) << json;
        Settings s;
        if (std::string(name) == "occlusion.samples") s.samples = 300;
        if (std::string(name) == "occlusion.strength") s.occlusionStrength = 1.5f;
        if (std::string(name) == "bounce.steps") s.bounceSteps = 0;
        EXPECT_EQ(validationError(s).rfind(std::string(name) + ": ", 0), 0u) << validationError(s);
    }
}

TEST(WorkspaceDocument, InvalidEditIsRefusedAndChangesNothing) {
    SettingsDocument doc(sphere());
    const uint64_t version = doc.version();
    try {
        doc.apply("samples", withSamples(1000));
        FAIL() << "accepted 1000 samples";
    } catch (const std::invalid_argument& e) {
        EXPECT_EQ(std::string(e.what()).rfind("occlusion.samples: ", 0), 0u) << e.what();
    }
    EXPECT_EQ(doc.version(), version);
    EXPECT_EQ(doc.settings().samples, Settings{}.samples);
    EXPECT_FALSE(doc.dirty());
    EXPECT_FALSE(doc.history().canUndo());
}

TEST(WorkspaceDocument, UndoRedoAndDirtyTracking) {
    SettingsDocument doc(sphere());
    const int start = doc.settings().samples;
    EXPECT_FALSE(doc.dirty());
    EXPECT_TRUE(doc.apply("samples 8", withSamples(8)));
    EXPECT_TRUE(doc.dirty());
    EXPECT_TRUE(doc.apply("samples 4", withSamples(4)));
    // A drag: one undo step however many frames it takes.
    EXPECT_TRUE(doc.apply("samples", withSamples(5), "drag"));
    doc.apply("samples", withSamples(6), "drag");
    doc.apply("samples", withSamples(7), "drag");
    doc.endGesture();
    EXPECT_EQ(doc.history().size(), 3u);
    EXPECT_TRUE(doc.undo());
    EXPECT_EQ(doc.settings().samples, 4);
    EXPECT_TRUE(doc.undo());
    EXPECT_EQ(doc.settings().samples, 8);
    EXPECT_TRUE(doc.undo());
    EXPECT_EQ(doc.settings().samples, start);
    EXPECT_FALSE(doc.dirty()); // back where the file began
    EXPECT_FALSE(doc.undo());
    EXPECT_TRUE(doc.redo());
    EXPECT_TRUE(doc.redo());
    EXPECT_EQ(doc.settings().samples, 4);
    EXPECT_TRUE(doc.dirty());
    // A new edit drops the redo list.
    doc.apply("samples 2", withSamples(2));
    EXPECT_FALSE(doc.redo());
    EXPECT_EQ(doc.settings().samples, 2);
}

TEST(WorkspaceDocument, SaveMakesCleanLoadClearsHistory) {
    TempDir t("save");
    SettingsDocument doc(sphere());
    doc.apply("samples 8", withSamples(8));
    const fs::path file = t.dir / "sub" / "mine.json";
    doc.saveTo(file);
    EXPECT_FALSE(doc.dirty());
    EXPECT_EQ(doc.path(), file);
    EXPECT_EQ(loadPreset(file).samples, 8);
    doc.apply("samples 4", withSamples(4));
    EXPECT_TRUE(doc.dirty());
    doc.revert();
    EXPECT_EQ(doc.settings().samples, 8);
    EXPECT_FALSE(doc.dirty());
    doc.apply("samples 2", withSamples(2));
    doc.load(file);
    EXPECT_FALSE(doc.history().canUndo());
    EXPECT_EQ(doc.settings().samples, 8);
    // A file that does not parse changes nothing.
    std::ofstream(t.dir / "bad.json") << R"({"version":1,"occlusion":{"samples":-3}})";
    EXPECT_THROW(doc.load(t.dir / "bad.json"), std::invalid_argument);
    EXPECT_EQ(doc.path(), file);
}

TEST(WorkspaceAutosave, WritesAtomicallyOncePerIntervalAndRemovesWhenClean) {
    TempDir t("autosave");
    SettingsDocument doc(sphere());
    const fs::path file = t.dir / "cfg" / "recovery.json";
    Autosave autosave(file, 5.0);
    autosave.tick(doc, 0.0);
    EXPECT_FALSE(fs::exists(file)); // clean: nothing to write
    doc.apply("samples 8", withSamples(8));
    EXPECT_TRUE(autosave.pending(doc));
    EXPECT_EQ(autosave.nextDue(doc), 5.0);
    autosave.tick(doc, 1.0); // within the interval
    EXPECT_FALSE(fs::exists(file));
    autosave.tick(doc, 5.0);
    ASSERT_TRUE(fs::exists(file));
    EXPECT_EQ(parsePreset(readText(file), "recovery").samples, 8);
    EXPECT_FALSE(autosave.pending(doc));
    // The next write replaces the file by a rename: the old inode keeps the whole old text.
    const int oldFd = ::open(file.c_str(), O_RDONLY);
    ASSERT_GE(oldFd, 0);
    struct stat before {};
    ::fstat(oldFd, &before);
    doc.apply("samples 4", withSamples(4));
    autosave.tick(doc, 10.0);
    struct stat after {};
    ASSERT_EQ(::stat(file.c_str(), &after), 0);
    EXPECT_NE(before.st_ino, after.st_ino);
    std::string oldText(size_t(before.st_size), '\0');
    EXPECT_EQ(::pread(oldFd, oldText.data(), oldText.size(), 0), ssize_t(oldText.size()));
    ::close(oldFd);
    EXPECT_EQ(parsePreset(oldText, "old").samples, 8);
    EXPECT_EQ(parsePreset(readText(file), "new").samples, 4);
    // No temporary is left beside it.
    size_t entries = 0;
    for (const auto& e : fs::directory_iterator(file.parent_path())) {
        (void)e;
        ++entries;
    }
    EXPECT_EQ(entries, 1u);
    // Clean again (undo to the start): the next tick removes the file.
    doc.undo();
    doc.undo();
    EXPECT_FALSE(doc.dirty());
    autosave.tick(doc, 15.0);
    EXPECT_FALSE(fs::exists(file));
    EXPECT_EQ(autosave.nextDue(doc), std::numeric_limits<double>::infinity());
}

TEST(WorkspaceAutosave, LeftoverIsOfferedAndRecovered) {
    TempDir t("recover");
    const fs::path file = t.dir / "recovery.json";
    savePreset(file, withSamples(12));
    Workspace ws("builtin:sphere", "test");
    ws.enableAutosave(file);
    ASSERT_TRUE(ws.recoveryText().has_value());
    ws.recover();
    EXPECT_EQ(ws.settings().samples, 12);
    EXPECT_TRUE(ws.dirty());
    EXPECT_TRUE(ws.history().canUndo()); // recovering is an edit like any other
    EXPECT_FALSE(ws.recoveryText().has_value());
    ws.discardRecovery();
    EXPECT_FALSE(fs::exists(file));
}

TEST(WorkspacePresets, SearchPathOrderShadowingAndErrors) {
    TempDir t("search");
    const fs::path user = t.dir / "user", shipped = t.dir / "shipped";
    fs::create_directories(user);
    fs::create_directories(shipped);
    savePreset(shipped / "alpha.json", withSamples(4));
    savePreset(shipped / "beta.json", withSamples(8));
    savePreset(user / "beta.json", withSamples(2));
    const PresetSearchPath path({{user, PresetOrigin::User}, {shipped, PresetOrigin::Shipped}});
    EXPECT_EQ(path.resolve("beta"), user / "beta.json"); // the first folder wins
    EXPECT_EQ(path.resolve("beta.json"), user / "beta.json");
    EXPECT_EQ(path.resolve("alpha"), shipped / "alpha.json");
    const std::string direct = (shipped / "beta.json").string();
    EXPECT_EQ(path.resolve(direct), shipped / "beta.json"); // an existing file is itself
    const auto list = path.list();
    ASSERT_EQ(list.size(), 3u);
    EXPECT_EQ(list[0].name, "beta");
    EXPECT_EQ(list[0].origin, PresetOrigin::User);
    EXPECT_FALSE(list[0].shadowed);
    EXPECT_EQ(list[1].name, "alpha");
    EXPECT_EQ(list[2].name, "beta");
    EXPECT_TRUE(list[2].shadowed);
    EXPECT_EQ(path.candidate("gamma", PresetOrigin::Shipped), shipped / "gamma.json");
    try {
        path.resolve("alpah");
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("did you mean 'alpha'?"), std::string::npos) << e.what();
    }
    // Reversed order, reversed winner.
    const PresetSearchPath reversed({{shipped, PresetOrigin::Shipped}, {user, PresetOrigin::User}});
    EXPECT_EQ(reversed.resolve("beta"), shipped / "beta.json");
}

TEST(WorkspacePreview, MovingCameraPreviewsRestingCameraRefines) {
    PreviewPolicy policy;
    Settings s;
    s.previewScale = 0.5f;
    ProgressiveOptions progressive;
    progressive.maxFrames = 32;
    const CameraPose a{{0, 0, -1}, {0, 1, 0}, {0, 0, 0}, 100.0};
    CameraPose b = a;
    b.distance = 90.0;
    policy.observe(a, 0.0);
    ViewDecision d = policy.decide(s, 400, 300, 1.0, progressive, 0.0);
    EXPECT_FALSE(d.preview); // the first view is full quality
    EXPECT_EQ(d.width, 400);
    EXPECT_EQ(d.progressive.maxFrames, 32);
    policy.observe(b, 1.0); // a move
    d = policy.decide(s, 400, 300, 1.0, progressive, 1.1);
    EXPECT_TRUE(d.preview);
    EXPECT_EQ(d.width, 200);
    EXPECT_EQ(d.height, 150);
    EXPECT_EQ(d.progressive.maxFrames, 1);
    EXPECT_EQ(d.settings.samples, s.samples / 4);
    EXPECT_DOUBLE_EQ(policy.restsAt(), 1.0 + PreviewPolicy::kRestSeconds);
    policy.observe(b, 1.15); // the same pose: no move
    d = policy.decide(s, 400, 300, 0.5, progressive, 1.0 + PreviewPolicy::kRestSeconds + 0.01);
    EXPECT_FALSE(d.preview); // at rest again: full quality, refined, at the render scale
    EXPECT_EQ(d.width, 200);
    EXPECT_EQ(d.settings.samples, s.samples);
    s.previewEnabled = false;
    policy.observe(a, 2.0);
    EXPECT_FALSE(policy.decide(s, 400, 300, 1.0, progressive, 2.05).preview);
}

TEST(WorkspaceOutput, NamesFollowBase) {
    const auto cli = framePlanForImage("out/a.b.png", {"depth", "normal"});
    ASSERT_EQ(cli.size(), 3u);
    EXPECT_EQ(cli[0].path, "out/a.b.png");
    EXPECT_EQ(cli[0].aov, "final");
    EXPECT_EQ(cli[1].path, "out/a.b.depth.exr");
    EXPECT_EQ(cli[2].path, "out/a.b.normal.exr");
    EXPECT_EQ(cli[2].aov, "normal");
    const auto exr = framePlanForImage("x.exr", {});
    ASSERT_EQ(exr.size(), 1u);
    EXPECT_EQ(exr[0].aov, "composite");
    const auto studio = framePlanForBase("dir/shot", true, true, {"id"});
    ASSERT_EQ(studio.size(), 3u);
    EXPECT_EQ(studio[0].path, "dir/shot.png");
    EXPECT_EQ(studio[0].aov, "final");
    EXPECT_EQ(studio[1].path, "dir/shot.exr");
    EXPECT_EQ(studio[1].aov, "composite");
    EXPECT_EQ(studio[2].path, "dir/shot.id.exr");
    EXPECT_EQ(framePlanForBase("dir/shot", false, false, {}).size(), 0u);
}

TEST(WorkspaceOutput, RenderUntilConvergedWritesEveryFileOfATinySphere) {
    const Scene scene = makeSphereScene();
    Renderer renderer(test::device(), scene);
    renderer.setSettings(Settings{});
    const int w = 24, h = 16;
    FrameJob job;
    job.camera = makeCamera(scene, CameraSpec{}, w, h);
    job.size = FrameSize::of(w, h);
    job.aovs = {"depth"};
    job.progressive.maxFrames = 5;
    job.progressive.minFrames = 2;
    job.progressive.tolerance = -1.0; // never converges by error: stops at maxFrames
    TempDir t("frame");
    job.files = framePlanForImage(t.dir / "sphere.png", job.aovs);
    job.statsPath = t.dir / "stats.json";
    job.statsContext = {"test device", &scene, job.camera, job.size};
    std::vector<int> frames;
    const FrameJobResult r = renderFrameToFiles(
        renderer, job, [&](const FrameStats& st) { frames.push_back(st.progress.frames); });
    EXPECT_EQ(frames, (std::vector<int>{1, 2, 3, 4, 5}));
    EXPECT_TRUE(r.stats.progress.converged);
    ASSERT_EQ(r.written.size(), 3u);
    const io::Image png = io::readImage(t.dir / "sphere.png");
    EXPECT_EQ(png.width, w);
    EXPECT_EQ(png.height, h);
    const io::Image depth = io::readImage(t.dir / "sphere.depth.exr");
    EXPECT_EQ(depth.width, w);
    // The sphere is framed in the middle: the centre pixel is nearer than the corner.
    const float centre = depth.floats[size_t(h / 2 * w + w / 2) * depth.channels.size()];
    const float corner = depth.floats[0];
    EXPECT_TRUE(std::isfinite(centre));
    EXPECT_GT(centre, 0.0f);
    EXPECT_NE(centre, corner);
    const auto stats = nlohmann::json::parse(readText(job.statsPath));
    EXPECT_EQ(stats["width"], w);
    EXPECT_EQ(stats["scene"]["name"], scene.name);
    EXPECT_FALSE(stats["passes_run"].empty());
    // Refinement off: exactly one plain render.
    ProgressiveOptions once;
    once.maxFrames = 1;
    int calls = 0;
    const FrameStats single =
        renderUntilConverged(renderer, job.camera, job.size, {}, once, [&](const FrameStats&) { ++calls; });
    EXPECT_EQ(calls, 1);
    EXPECT_EQ(single.progress.frames, 1);
}

} // namespace
} // namespace semshade
