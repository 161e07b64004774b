// The studio's UI-free logic: undo/redo history, region flag editing and paint-node mapping,
// orbit camera math, and how the buffer inspector colours buffers.
#include "AovDisplay.hpp"
#include "Bookmarks.hpp"
#include "CameraController.hpp"
#include "RegionFlags.hpp"
#include "preset/Preset.hpp"
#include "scene/RegionLevels.hpp"
#include "scene/SceneSource.hpp"
#include "shared/gbuffer_types.h"
#include "workspace/EditHistory.hpp"

#include <cmath>
#include <gtest/gtest.h>

namespace semshade::studio {
namespace {

Settings withSamples(int n) {
    Settings s;
    s.samples = n;
    return s;
}

TEST(EditHistory, UndoRedoRestoreExactSettings) {
    EditHistory h;
    const Settings a = withSamples(16), b = withSamples(8), c = withSamples(4);
    h.record("samples 8", a, b);
    h.record("samples 4", b, c);
    ASSERT_TRUE(h.canUndo());
    EXPECT_EQ(h.undoLabel(), "samples 4");
    EXPECT_EQ(h.undo()->samples, 8);
    EXPECT_EQ(h.undo()->samples, 16);
    EXPECT_FALSE(h.canUndo());
    EXPECT_FALSE(h.undo().has_value());
    EXPECT_EQ(h.redo()->samples, 8);
    EXPECT_EQ(h.redoLabel(), "samples 4");
    EXPECT_EQ(h.redo()->samples, 4);
    EXPECT_FALSE(h.redo().has_value());
}

TEST(EditHistory, NewEditDropsRedo) {
    EditHistory h;
    h.record("a", withSamples(16), withSamples(8));
    h.record("b", withSamples(8), withSamples(4));
    h.undo();
    h.record("c", withSamples(8), withSamples(2));
    EXPECT_FALSE(h.canRedo());
    EXPECT_EQ(h.size(), 2u);
    EXPECT_EQ(h.undo()->samples, 8);
}

TEST(EditHistory, GestureMergesIntoOneEntryUntilEnded) {
    EditHistory h;
    // A slider drag: many frames, one undo step back to where it began.
    h.record("samples", withSamples(16), withSamples(15), "samples");
    h.record("samples", withSamples(15), withSamples(12), "samples");
    h.record("samples", withSamples(12), withSamples(9), "samples");
    EXPECT_EQ(h.size(), 1u);
    h.endGesture();
    h.record("samples", withSamples(9), withSamples(7), "samples");
    EXPECT_EQ(h.size(), 2u);
    EXPECT_EQ(h.undo()->samples, 9);
    EXPECT_EQ(h.undo()->samples, 16);
    // A different key never merges.
    EditHistory k;
    k.record("a", withSamples(16), withSamples(8), "a");
    k.record("b", withSamples(8), withSamples(4), "b");
    EXPECT_EQ(k.size(), 2u);
}

TEST(EditHistory, NoOpEditsAreNotRecorded) {
    EditHistory h;
    h.record("nothing", withSamples(16), withSamples(16));
    EXPECT_EQ(h.size(), 0u);
    // A gesture that returns to its start vanishes.
    h.record("drag", withSamples(16), withSamples(10), "drag");
    h.record("drag", withSamples(10), withSamples(16), "drag");
    EXPECT_EQ(h.size(), 0u);
    EXPECT_FALSE(h.canUndo());
}

TEST(EditHistory, RegionFlagEditsUndo) {
    EditHistory h;
    Settings before;
    Settings after = before;
    ASSERT_TRUE(setOwnFlag(after, "cluster/core", RegionFlag::CastsShadow, false));
    h.record("paint", before, after, "paint");
    const Settings u = *h.undo();
    EXPECT_TRUE(u.regionFlags.empty());
    EXPECT_EQ(presetToJson(*h.redo()), presetToJson(after));
}

class SpheresScene : public ::testing::Test {
  protected:
    Scene scene = makeSpheresScene(600, 3);
    int cluster = scene.findNode("cluster"), core = scene.findNode("cluster/core"),
        satellite = scene.findNode("satellite");
};

TEST_F(SpheresScene, OwnFlagsInheritAndReset) {
    ASSERT_GE(cluster, 0);
    ASSERT_GE(core, 0);
    Settings s;
    EXPECT_FALSE(ownFlag(s, "cluster", RegionFlag::CastsShadow).has_value());
    EXPECT_TRUE(resolveFlags(scene, s).get(core, RegionFlag::CastsShadow));
    // Off on the parent: the child inherits it.
    EXPECT_TRUE(setOwnFlag(s, "cluster", RegionFlag::CastsShadow, false));
    EXPECT_FALSE(setOwnFlag(s, "cluster", RegionFlag::CastsShadow, false)); // unchanged
    ResolvedFlags r = resolveFlags(scene, s);
    EXPECT_FALSE(r.get(cluster, RegionFlag::CastsShadow));
    EXPECT_FALSE(r.get(core, RegionFlag::CastsShadow));
    EXPECT_TRUE(r.get(core, RegionFlag::ReceivesShadow));
    EXPECT_TRUE(r.get(satellite, RegionFlag::CastsShadow));
    // The child overrides its parent.
    setOwnFlag(s, "cluster/core", RegionFlag::CastsShadow, true);
    EXPECT_TRUE(resolveFlags(scene, s).get(core, RegionFlag::CastsShadow));
    // Back to inherit: the entry disappears when empty.
    setOwnFlag(s, "cluster/core", RegionFlag::CastsShadow, std::nullopt);
    EXPECT_EQ(s.regionFlags.count("cluster/core"), 0u);
    EXPECT_FALSE(resolveFlags(scene, s).get(core, RegionFlag::CastsShadow));
    // Written as preset keys.
    EXPECT_NE(presetToJson(s).find("\"casts_shadow\": false"), std::string::npos);
    EXPECT_STREQ(flagKey(RegionFlag::ReceivesOcclusion), "receives_occlusion");
}

TEST_F(SpheresScene, VisibleIsAFifthInheritedFlag) {
    Settings s;
    EXPECT_TRUE(resolveFlags(scene, s).get(core, RegionFlag::Visible));
    EXPECT_TRUE(setOwnFlag(s, "cluster", RegionFlag::Visible, false));
    const ResolvedFlags r = resolveFlags(scene, s);
    EXPECT_FALSE(r.get(cluster, RegionFlag::Visible));
    EXPECT_FALSE(r.get(core, RegionFlag::Visible));    // inherited
    EXPECT_TRUE(r.get(core, RegionFlag::CastsShadow)); // the other four are untouched
    EXPECT_TRUE(r.get(satellite, RegionFlag::Visible));
    EXPECT_NE(presetToJson(s).find("\"visible\": false"), std::string::npos);
    EXPECT_STREQ(flagKey(RegionFlag::Visible), "visible");
    setOwnFlag(s, "cluster", RegionFlag::Visible, std::nullopt);
    EXPECT_TRUE(s.regionFlags.empty());
}

TEST_F(SpheresScene, PaintNodeFollowsTheLevel) {
    uint32_t inCore = 0;
    while (inCore < scene.instances.size() && int(scene.instances[inCore].node) != core)
        ++inCore;
    ASSERT_LT(inCore, scene.instances.size());
    const RegionLevels lv(scene, Settings{});
    EXPECT_EQ(paintNode(scene, inCore, 0), cluster);               // compartment depth 0
    EXPECT_EQ(paintNode(scene, inCore, 1), core);                  // depth 1
    EXPECT_EQ(paintNode(scene, inCore, lv.moleculeLevel()), core); // molecules: own compartment
    EXPECT_EQ(paintNode(scene, inCore, lv.atomLevel()), core);     // atoms: own compartment
    EXPECT_EQ(paintNode(scene, uint32_t(scene.instances.size()), 0), -1);
}

TEST_F(SpheresScene, BrushCollectsDistinctNodes) {
    uint32_t a = 0, b = 0;
    while (int(scene.instances[a].node) != core)
        ++a;
    while (int(scene.instances[b].node) != satellite)
        ++b;
    io::Image id;
    id.width = 8;
    id.height = 4;
    id.isUint = true;
    id.channels = {"instance", "atom"};
    id.uints.assign(id.pixelCount() * 2, SEMSHADE_BACKGROUND);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 8; ++x) {
            const size_t p = size_t(y) * 8 + size_t(x);
            if (x >= 2 && x < 4) id.uints[p * 2] = a, id.uints[p * 2 + 1] = 0;
            if (x >= 5) id.uints[p * 2] = b, id.uints[p * 2 + 1] = 1;
        }
    EXPECT_FALSE(instanceAt(id, 0, 0).has_value());
    EXPECT_EQ(*instanceAt(id, 2, 1), a);
    EXPECT_FALSE(instanceAt(id, 8, 0).has_value());
    EXPECT_FALSE(instanceAt(id, -1, 0).has_value());
    EXPECT_EQ(nodesUnderBrush(scene, id, 1, 2, 1, 0), std::vector<int>{core});
    EXPECT_TRUE(nodesUnderBrush(scene, id, 1, 0, 1, 0).empty()); // background
    EXPECT_EQ(nodesUnderBrush(scene, id, 1, 4, 1, 1), (std::vector<int>{core, satellite}));
    EXPECT_EQ(nodesUnderBrush(scene, id, 0, 3, 1, 0), std::vector<int>{cluster});
    const auto img = paintNodeImage(scene, id, 1);
    EXPECT_EQ(img[0], -1);
    EXPECT_EQ(img[2], core);
    EXPECT_EQ(img[7], satellite);
}

TEST_F(SpheresScene, InstanceCounts) {
    const auto own = instancesPerNode(scene, false), all = instancesPerNode(scene, true);
    size_t total = 0;
    for (size_t n : own)
        total += n;
    EXPECT_EQ(total, scene.instances.size());
    EXPECT_EQ(all[size_t(cluster)], own[size_t(cluster)] + own[size_t(core)]);
    EXPECT_EQ(all[size_t(core)], own[size_t(core)]);
}

double angleBetween(const glm::dvec3& a, const glm::dvec3& b) {
    return std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0));
}

TEST_F(SpheresScene, OrbitTurnsWithTheDrag) {
    CameraController cam(scene, 1.5);
    const Camera c0 = cam.camera(300, 200);
    cam.orbitPixels(50, 0);
    // Dragging right: the camera moves to its left, so the view direction turns toward +right.
    EXPECT_GT(glm::dot(cam.viewDir(), c0.right), 0.1);
    EXPECT_NEAR(angleBetween(cam.viewDir(), c0.forward), 50 * 0.008, 1e-9);
    CameraController cam2(scene, 1.5);
    cam2.orbitPixels(0, 40);
    // Dragging down (screen y down): the camera moves up, the view direction turns toward -up.
    EXPECT_LT(glm::dot(cam2.viewDir(), c0.up), -0.1);
    // Orthonormal after many turns; distance to the target unchanged.
    const double d = cam.orbitDistance();
    for (int i = 0; i < 500; ++i)
        cam.orbitPixels(13, -7);
    EXPECT_NEAR(glm::length(cam.viewDir()), 1.0, 1e-12);
    EXPECT_NEAR(glm::length(cam.up()), 1.0, 1e-12);
    EXPECT_NEAR(glm::dot(cam.viewDir(), cam.up()), 0.0, 1e-12);
    EXPECT_DOUBLE_EQ(cam.orbitDistance(), d);
    const Camera c = cam.camera(300, 200);
    EXPECT_NEAR(glm::length(c.target - scene.centre()), 0.0, 1e-9);
    EXPECT_NEAR(c.distance, d, 1e-9);
}

TEST_F(SpheresScene, ZoomChangesTheSceneDistance) {
    CameraController cam(scene, 1.0);
    const double d0 = cam.sceneDistance();
    EXPECT_NEAR(d0, framingDistance(scene, CameraSpec{}, 1.0), 1e-9);
    cam.zoom(1.0);
    EXPECT_NEAR(cam.sceneDistance(), d0 * CameraController::kZoomFactor, 1e-9);
    cam.zoom(-2.0);
    EXPECT_NEAR(cam.sceneDistance(), d0 / CameraController::kZoomFactor, 1e-9);
    cam.zoom(1000.0);
    EXPECT_DOUBLE_EQ(cam.orbitDistance(), cam.minDistance());
    cam.zoom(-1000.0);
    EXPECT_DOUBLE_EQ(cam.orbitDistance(), cam.maxDistance());
    cam.reset(1.0);
    EXPECT_NEAR(cam.sceneDistance(), d0, 1e-9);
    // The levels the camera selects follow that distance.
    const RegionLevels lv(scene, Settings{});
    cam.setDistance(double(lv.thresholds()[0]) * 2.0);
    EXPECT_EQ(lv.select(cam.camera(100, 100).distance).levelK, lv.levels()[0]);
}

TEST_F(SpheresScene, PanKeepsTheViewAndMovesTheTarget) {
    CameraController cam(scene, 1.0);
    const Camera c0 = cam.camera(400, 400);
    cam.panPixels(100, 0, 400);
    const Camera c1 = cam.camera(400, 400);
    EXPECT_NEAR(angleBetween(c1.forward, c0.forward), 0.0, 1e-12);
    // Drag right: the scene follows the cursor, the camera moves left by 1/4 of the view width
    // at the target's depth.
    const double viewHeight = 2.0 * cam.orbitDistance() * std::tan(glm::radians(20.0));
    EXPECT_NEAR(glm::dot(c1.target - c0.target, c0.right), -0.25 * viewHeight, 1e-6);
    EXPECT_NEAR(glm::dot(c1.target - c0.target, c0.up), 0.0, 1e-9);
    // The distance semantic levels use is to the scene centre, not the pan target.
    EXPECT_NEAR(c1.distance, glm::length(c1.position - scene.centre()), 1e-9);
    EXPECT_GT(c1.distance, cam.orbitDistance());
    cam.reset(1.0);
    EXPECT_EQ(cam.pan(), glm::dvec3(0.0));
}

TEST(AovDisplay, IdsHashToVisibleColoursAndBackgroundStaysBlack) {
    EXPECT_EQ(hashColor(7), hashColor(7));
    EXPECT_NE(hashColor(7), hashColor(8));
    for (uint32_t i = 0; i < 1000; ++i)
        for (int c = 0; c < 3; ++c)
            EXPECT_GE(hashColor(i) >> (8 * c) & 255u, 48u);
    io::Image id;
    id.width = 2;
    id.height = 1;
    id.isUint = true;
    id.channels = {"instance", "atom"};
    id.uints = {SEMSHADE_BACKGROUND, SEMSHADE_BACKGROUND, 0, 5};
    const DisplayImage d = toDisplay("id", id);
    EXPECT_EQ(d.rgba[0], 0);
    EXPECT_EQ(d.rgba[3], 255);
    EXPECT_EQ(d.rgba[4], uint8_t(hashColor(0) & 255u));
    EXPECT_EQ(probeText(id, 0, 0), "instance background  atom background");
    EXPECT_EQ(probeText(id, 1, 0), "instance 0  atom 5");
    EXPECT_EQ(probeText(id, 2, 0), "");
}

TEST(AovDisplay, FloatBuffersMapToDisplayRange) {
    io::Image f;
    f.width = 2;
    f.height = 1;
    f.channels = {"R", "G", "B"};
    f.floats = {0.0f, 0.5f, 1.0f, 2.0f, -1.0f, 0.25f};
    const DisplayImage fin = toDisplay("final", f); // already display-encoded
    EXPECT_EQ(fin.rgba[0], 0);
    EXPECT_EQ(fin.rgba[1], 128);
    EXPECT_EQ(fin.rgba[2], 255);
    EXPECT_EQ(fin.rgba[4], 255); // clamped
    EXPECT_EQ(fin.rgba[5], 0);
    io::Image n = f;
    n.floats = {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, -1.0f};
    const DisplayImage nd = toDisplay("normal", n);
    EXPECT_EQ(nd.rgba[0], 0); // background
    EXPECT_EQ(nd.rgba[4], 128);
    EXPECT_EQ(nd.rgba[6], 0);
    io::Image depth;
    depth.width = 3;
    depth.height = 1;
    depth.channels = {"Z"};
    depth.floats = {0.0f, 10.0f, 20.0f};
    const DisplayImage dd = toDisplay("depth", depth);
    EXPECT_EQ(dd.rgba[0], 0);          // background black
    EXPECT_EQ(dd.rgba[4], 255);        // nearest brightest
    EXPECT_LT(dd.rgba[8], dd.rgba[4]); // farther darker
    EXPECT_GT(dd.rgba[8], 0);
    EXPECT_EQ(probeText(depth, 1, 0), "Z 10");
}

TEST(Bookmarks, CurrentViewMatchesTheCliCameraAndComesBack) {
    const Scene scene = makeSpheresScene(600, 3);
    CameraController cam(scene, 1.5);
    cam.orbit(0.7, -0.3);
    cam.zoom(2.0);
    Settings s;
    const size_t i = addBookmark(s, cam, "side");
    ASSERT_EQ(s.bookmarks.size(), 1u);
    const CameraBookmark& b = s.bookmarks[i];
    EXPECT_EQ(b.name, "side");
    // The bookmark renders the same camera through `semshade render --bookmark` (makeCamera).
    CameraSpec spec;
    spec.distance = b.distance;
    spec.viewDir = {b.viewDir[0], b.viewDir[1], b.viewDir[2]};
    spec.up = {b.up[0], b.up[1], b.up[2]};
    spec.fovYDegrees = cam.fovYDegrees();
    const Camera cli = makeCamera(scene, spec, 300, 200), studio = cam.camera(300, 200);
    EXPECT_LT(glm::length(cli.position - studio.position), 1e-4 * b.distance);
    EXPECT_LT(glm::length(cli.forward - studio.forward), 1e-6);
    EXPECT_LT(glm::length(cli.up - studio.up), 1e-6);
    // Elsewhere and back.
    const glm::dvec3 before = studio.position;
    cam.orbit(-1.2, 0.4);
    cam.panPixels(30, 10, 200);
    cam.zoom(-3.0);
    ASSERT_TRUE(applyBookmark(cam, b));
    EXPECT_LT(glm::length(cam.camera(300, 200).position - before), 1e-4 * b.distance);
    EXPECT_EQ(glm::length(cam.pan()), 0.0);
    // Survives the preset round trip.
    EXPECT_EQ(parsePreset(presetToJson(s), "b.json").bookmarks, s.bookmarks);
    // Unusable vectors are refused and change nothing.
    CameraBookmark bad = b;
    bad.up = bad.viewDir;
    EXPECT_FALSE(applyBookmark(cam, bad));
    EXPECT_LT(glm::length(cam.camera(300, 200).position - before), 1e-4 * b.distance);
}

TEST(Bookmarks, NamesStayNonEmptyAndUnique) {
    const Scene scene = makeSpheresScene(600, 3);
    const CameraController cam(scene, 1.0);
    Settings s;
    addBookmark(s, cam, "view");
    addBookmark(s, cam, "view");
    addBookmark(s, cam, "");
    ASSERT_EQ(s.bookmarks.size(), 3u);
    EXPECT_EQ(s.bookmarks[1].name, "view 2");
    EXPECT_EQ(s.bookmarks[2].name, "view 3");
    EXPECT_NE(renameBookmark(s, 1, "view"), "");
    EXPECT_NE(renameBookmark(s, 1, ""), "");
    EXPECT_NE(renameBookmark(s, 7, "x"), "");
    EXPECT_EQ(renameBookmark(s, 1, "view 2"), ""); // its own name
    EXPECT_EQ(renameBookmark(s, 1, "close-up"), "");
    EXPECT_EQ(s.bookmarks[1].name, "close-up");
    EXPECT_TRUE(deleteBookmark(s, 0));
    EXPECT_FALSE(deleteBookmark(s, 5));
    ASSERT_EQ(s.bookmarks.size(), 2u);
    EXPECT_EQ(s.bookmarks[0].name, "close-up");
    EXPECT_EQ(uniqueBookmarkName(s, "view"), "view");
}

TEST(Thumbnails, ShrinkKeepsAspectAndSamplesPixelCentres) {
    io::Image id;
    id.width = 8;
    id.height = 4;
    id.isUint = true;
    id.channels = {"instance", "atom"};
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 8; ++x) {
            id.uints.push_back(uint32_t(y * 8 + x));
            id.uints.push_back(7u);
        }
    const io::Image small = shrinkNearest(id, 4);
    ASSERT_EQ(small.width, 4);
    ASSERT_EQ(small.height, 2);
    ASSERT_TRUE(small.isUint);
    // Output pixel (x, y) samples input (2x + 1, 2y + 1): ids are copied, never blended.
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 4; ++x) {
            EXPECT_EQ(small.uints[(size_t(y) * 4 + size_t(x)) * 2], uint32_t((2 * y + 1) * 8 + 2 * x + 1));
            EXPECT_EQ(small.uints[(size_t(y) * 4 + size_t(x)) * 2 + 1], 7u);
        }
    EXPECT_EQ(shrinkNearest(id, 16).width, 8); // never enlarged
}

} // namespace
} // namespace semshade::studio
