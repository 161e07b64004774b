// Semantic levels, region labelling, per-region flags, the parameter table and presets.
#include "TestDevice.hpp"
#include "preset/ParameterTable.hpp"
#include "preset/Preset.hpp"
#include "render/Renderer.hpp"
#include "scene/RegionLevels.hpp"
#include "scene/SceneSource.hpp"
#include "shared/frame_layout.h"
#include "shared/regions.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>

namespace semshade {
namespace {

// plasma; virion ⊃ envelope, capsid ⊃ genome — the paper's Fig. 1 hierarchy, one molecule each.
Scene hierarchyScene() {
    Scene s;
    const int plasma = s.addNode("plasma");
    const int virion = s.addNode("virion");
    const int envelope = s.addNode("envelope", virion);
    const int capsid = s.addNode("capsid", virion);
    const int genome = s.addNode("genome", capsid);
    MoleculeTemplate t;
    t.name = "ball";
    t.atoms = {glm::vec4(0, 0, 0, 2.0f), glm::vec4(2.5f, 0, 0, 1.5f)};
    t.colors = {packColor(200, 50, 50), packColor(50, 200, 50)};
    s.templates.push_back(t);
    const int nodes[] = {plasma, virion, envelope, capsid, genome};
    for (int i = 0; i < 5; ++i) {
        Instance inst;
        inst.node = uint32_t(nodes[i]);
        inst.position = glm::dvec3(-20.0 + 10.0 * i, 0.0, 0.0);
        s.instances.push_back(inst);
    }
    s.finalize();
    return s;
}

TEST(Levels, SelectionBlendsBetweenThresholdsAndHoldsOutside) {
    const Scene scene = hierarchyScene(); // depth 2: levels 0,1,2, molecules 3, atoms 4
    Settings s;
    s.thresholds = {1000, 500, 250, 100, 50};
    const RegionLevels levels(scene, s);
    ASSERT_EQ(levels.levels().size(), 5u);
    EXPECT_EQ(levels.moleculeLevel(), 3);
    EXPECT_EQ(levels.atomLevel(), 4);

    LevelSelection a = levels.select(5000);
    EXPECT_EQ(a.levelK, 0);
    EXPECT_FALSE(a.twoLevels());
    LevelSelection b = levels.select(750);
    EXPECT_EQ(b.levelK, 0);
    EXPECT_EQ(b.levelK1, 1);
    EXPECT_FLOAT_EQ(b.t, 0.5f);
    // Exactly on a threshold: that level alone, one region set.
    LevelSelection c = levels.select(500);
    EXPECT_EQ(c.levelK, 1);
    EXPECT_EQ(c.levelK1, 1);
    EXPECT_FALSE(c.twoLevels());
    LevelSelection d = levels.select(10);
    EXPECT_EQ(d.levelK, 4);
    EXPECT_FALSE(d.twoLevels());
    // Continuity: the effective level (k + t) never jumps for a 1% camera move.
    double previous = -1;
    for (double dist = 2000; dist > 20; dist *= 0.99) {
        const LevelSelection sel = levels.select(dist);
        const double effective = sel.indexK + sel.t;
        if (previous >= 0) {
            EXPECT_LE(std::abs(effective - previous), 0.05) << "at distance " << dist;
        }
        previous = effective;
    }
}

TEST(Levels, BadThresholdsAndLevelsAreRejected) {
    const Scene scene = hierarchyScene();
    Settings s;
    s.thresholds = {100, 200, 50, 25, 10};
    EXPECT_THROW(RegionLevels(scene, s), std::invalid_argument);
    s.thresholds = {100, 50};
    EXPECT_THROW(RegionLevels(scene, s), std::invalid_argument);
    s.thresholds = {};
    s.levels = {0, 7};
    EXPECT_THROW(RegionLevels(scene, s), std::invalid_argument);
}

TEST(Levels, CompartmentRegionIsTheAncestorAtTheLevel) {
    const Scene scene = hierarchyScene();
    const RegionLevels levels(scene, Settings{});
    const int virion = scene.findNode("virion"), capsid = scene.findNode("virion/capsid");
    // Instance 4 lives in virion/capsid/genome.
    EXPECT_EQ(levels.instanceRegion(0, 4), uint32_t(virion + 1));
    EXPECT_EQ(levels.instanceRegion(1, 4), uint32_t(capsid + 1));
    EXPECT_EQ(levels.instanceRegion(2, 4), uint32_t(scene.findNode("virion/capsid/genome") + 1));
    // Shallower compartments keep their own id at deeper levels (depth min(L, depth)).
    EXPECT_EQ(levels.instanceRegion(2, 0), uint32_t(scene.findNode("plasma") + 1));
    // Molecule level: every instance its own region; atom level: marker for the kernel.
    EXPECT_NE(levels.instanceRegion(3, 1), levels.instanceRegion(3, 2));
    EXPECT_EQ(levels.instanceRegion(4, 1), RegionLevels::kAtomLevel);
}

TEST(Levels, FlagsInheritUnlessSetAndUnknownPathsAreReported) {
    const Scene scene = hierarchyScene();
    Settings s;
    s.regionFlags["virion"].castsShadow = false;
    s.regionFlags["virion/capsid"].castsShadow = true;
    s.regionFlags["virion/capsid/genome"].receivesOcclusion = false;
    s.regionFlags["nowhere/else"].castsOcclusion = false;
    s.regionFlags["virion/capsid"].visible = false;
    std::vector<std::string> unknown;
    const auto f = resolveRegionFlags(scene, s, &unknown);
    ASSERT_EQ(unknown.size(), 1u);
    EXPECT_EQ(unknown[0], "nowhere/else");
    EXPECT_EQ(f[scene.findNode("plasma")], 63u); // every flag, visible and outline included
    s.regionFlags["virion"].outline = false;     // outline inherits by path like the others
    const auto g = resolveRegionFlags(scene, s);
    EXPECT_FALSE(g[scene.findNode("virion/capsid/genome")] & SEMSHADE_FLAG_OUTLINE);
    EXPECT_TRUE(g[scene.findNode("plasma")] & SEMSHADE_FLAG_OUTLINE);
    EXPECT_TRUE(f[scene.findNode("virion/envelope")] & SEMSHADE_FLAG_VISIBLE);
    EXPECT_FALSE(f[scene.findNode("virion")] & SEMSHADE_FLAG_CASTS_SHADOW);
    EXPECT_FALSE(f[scene.findNode("virion/envelope")] & SEMSHADE_FLAG_CASTS_SHADOW);
    EXPECT_TRUE(f[scene.findNode("virion/capsid")] & SEMSHADE_FLAG_CASTS_SHADOW);
    const uint32_t genome = f[scene.findNode("virion/capsid/genome")];
    EXPECT_TRUE(genome & SEMSHADE_FLAG_CASTS_SHADOW);
    EXPECT_FALSE(genome & SEMSHADE_FLAG_RECEIVES_OCCLUSION);
    EXPECT_FALSE(f[scene.findNode("virion/capsid")] & SEMSHADE_FLAG_VISIBLE);
    EXPECT_FALSE(genome & SEMSHADE_FLAG_VISIBLE); // inherited from the hidden capsid
}

TEST(Levels, LabelKernelMatchesHostRegionsAtEveryPixel) {
    const Scene scene = hierarchyScene();
    Settings s;
    s.thresholds = {100, 60, 40, 20, 10};
    s.regionFlags["plasma"].castsOcclusion = false;
    Renderer r(test::device(), scene);
    r.setSettings(s);
    CameraSpec spec;
    spec.distance = 50.0; // between levels 1 and 2: t = 0.5
    const Camera cam = makeCamera(scene, spec, 96, 40);
    const FrameStats stats = r.render(cam, FrameSize::of(96, 40), {"id", "region", "region-next"});
    EXPECT_EQ(stats.levels.levelK, 1);
    EXPECT_EQ(stats.levels.levelK1, 2);
    const io::Image id = r.readAov("id"), rk = r.readAov("region"), rk1 = r.readAov("region-next");
    int covered = 0;
    for (size_t i = 0; i < id.pixelCount(); ++i) {
        const uint32_t inst = id.uints[2 * i];
        if (inst == 0xffffffffu) {
            EXPECT_EQ(rk.uints[i], 0u);
            continue;
        }
        ++covered;
        EXPECT_EQ(rk.uints[i], r.levels().instanceRegion(1, inst)) << "pixel " << i;
        EXPECT_EQ(rk1.uints[i], r.levels().instanceRegion(2, inst)) << "pixel " << i;
    }
    EXPECT_GT(covered, 25);
}

TEST(Levels, AtomLevelRegionsDifferPerAtomAndPackNonZero) {
    EXPECT_NE(semshade_atom_region(3, 0), semshade_atom_region(3, 1));
    EXPECT_NE(semshade_atom_region(3, 0), semshade_atom_region(4, 0));
    for (uint32_t id : {1u, 2u, 65535u, 65536u, 0xfffffffeu, semshade_atom_region(7, 9)})
        EXPECT_NE(semshade_pack_region(id), 0u);
    EXPECT_EQ(semshade_pack_region(1234u), 1234u);
}

TEST(Parameters, TableCoversSettingsAndRoundTripsText) {
    Settings s;
    for (const auto& def : parameterTable()) {
        const std::string text = def.get(s);
        Settings t;
        def.set(t, text);
        EXPECT_EQ(def.get(t), text) << def.name;
        EXPECT_FALSE(def.description.empty()) << def.name;
    }
    const ParamDef* samples = findParameter("occlusion.samples");
    ASSERT_NE(samples, nullptr);
    EXPECT_EQ(samples->flag(), "--occlusion-samples");
    try {
        samples->set(s, "300");
        FAIL() << "no error";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("[0, 256]"), std::string::npos) << e.what();
    }
    EXPECT_THROW(findParameter("shading.mode")->set(s, "fancy"), std::invalid_argument);
    EXPECT_EQ(closestParameterName("occlusion.sample"), "occlusion.samples");
}

TEST(Presets, ErrorsNameTheJsonPathAndRange) {
    const auto message = [](const std::string& text) {
        try {
            parsePreset(text, "p.json");
        } catch (const std::invalid_argument& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message(R"({"version":1,"occlusion":{"samples":999}})").find("p.json: /occlusion/samples"),
              std::string::npos);
    EXPECT_NE(message(R"({"version":1,"occlusion":{"samples":999}})").find("[0, 256]"), std::string::npos);
    EXPECT_NE(message(R"({"version":1,"occlusion":{"sample":4}})").find("did you mean /occlusion/samples"),
              std::string::npos);
    EXPECT_NE(message(R"({"version":1,"occlusion":{"samples":"many"}})").find("expected a number"),
              std::string::npos);
    EXPECT_NE(message(R"({"occlusion":{}})").find("/version"), std::string::npos);
    EXPECT_NE(message(R"({"version":1,"regions":{"virion":{"casts":true}}})").find("/regions/virion/casts"),
              std::string::npos);
    EXPECT_NE(message("{not json").find("invalid JSON"), std::string::npos);
}

TEST(Presets, PartialFilesTakeDefaultsAndSavingRoundTrips) {
    const Settings s = parsePreset(
        R"({"version":1,"name":"mine","description":"kept","shading":{"mode":"ssao"},"occlusion":{"samples":8},
                                      "regions":{"virion/capsid":{"casts_shadow":false}}})",
        "p.json");
    EXPECT_EQ(s.mode, ShadingMode::Ssao);
    EXPECT_EQ(s.samples, 8);
    EXPECT_EQ(s.presetName, "mine");
    EXPECT_EQ(s.presetDescription, "kept");
    EXPECT_EQ(s.farRadius, Settings{}.farRadius);
    ASSERT_TRUE(s.regionFlags.count("virion/capsid"));
    EXPECT_EQ(s.regionFlags.at("virion/capsid").castsShadow, std::optional<bool>(false));
    const std::string once = presetToJson(s);
    EXPECT_EQ(presetToJson(parsePreset(once, "again.json")), once);

    const auto dir = std::filesystem::temp_directory_path() / "semshade-preset-test";
    std::filesystem::create_directories(dir);
    const auto file = dir / "p.json";
    savePreset(file, s);
    EXPECT_EQ(presetToJson(loadPreset(file)), once);
    std::filesystem::remove_all(dir);
}

TEST(Presets, ShippedPresetsLoad) {
    const std::filesystem::path dir = SEMSHADE_SOURCE_DIR "/presets";
    int count = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
        if (e.path().extension() != ".json") continue;
        EXPECT_NO_THROW(loadPreset(e.path())) << e.path();
        ++count;
    }
    EXPECT_GE(count, 3);
}

} // namespace
} // namespace semshade

namespace semshade {
namespace {

TEST(Presets, CameraBookmarksRoundTripAndReportBadEntries) {
    const Settings s = parsePreset(R"({"version":1,"camera":{"bookmarks":[
        {"name":"far","distance":6000},{"name":"side","distance":250.5,"view_dir":[1,0,0],"up":[0,0,1]}]}})",
                                   "b.json");
    ASSERT_EQ(s.bookmarks.size(), 2u);
    EXPECT_EQ(s.bookmarks[0].name, "far");
    EXPECT_EQ(s.bookmarks[0].viewDir, (Vec3f{0.0f, 0.0f, -1.0f}));
    EXPECT_DOUBLE_EQ(s.bookmarks[1].distance, 250.5);
    EXPECT_EQ(s.bookmarks[1].up, (Vec3f{0.0f, 0.0f, 1.0f}));
    EXPECT_EQ(parsePreset(presetToJson(s), "again.json").bookmarks, s.bookmarks);
    const auto message = [](const std::string& text) {
        try {
            parsePreset(text, "b.json");
        } catch (const std::invalid_argument& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message(R"({"version":1,"camera":{"bookmarks":[{"name":"x","distance":-1}]}})")
                  .find("b.json: /camera/bookmarks/0/distance"),
              std::string::npos);
    EXPECT_NE(
        message(R"({"version":1,"camera":{"bookmarks":[{"name":"x","distance":5,"view_dir":[0,0,0]}]}})")
            .find("/camera/bookmarks/0/view_dir"),
        std::string::npos);
    EXPECT_NE(message(R"({"version":1,"camera":{"views":[]}})").find("/camera/views"), std::string::npos);
}

TEST(Parameters, MovingCameraSettingsFollowTheDocumentedRule) {
    Settings s;
    s.samples = 16;
    s.bounceSamples = 8;
    s.shadowSteps = 32;
    s.occlusionBlurRadius = 4;
    s.bounceBlurRadius = 3;
    s.shadowBlurRadius = 0;
    s.previewScale = 0.5f;
    const Settings p = movingCameraSettings(s);
    EXPECT_EQ(p.samples, 4);
    EXPECT_EQ(p.bounceSamples, 4);
    EXPECT_EQ(p.shadowSteps, 16);
    EXPECT_EQ(p.occlusionBlurRadius, 2);
    EXPECT_EQ(p.bounceBlurRadius, 2); // 1.5 rounds half away from zero
    EXPECT_EQ(p.shadowBlurRadius, 0); // off stays off
    // Everything else is the full frame's: the same view, levels, flags and lights.
    Settings q = p;
    q.samples = s.samples;
    q.bounceSamples = s.bounceSamples;
    q.shadowSteps = s.shadowSteps;
    q.occlusionBlurRadius = s.occlusionBlurRadius;
    q.bounceBlurRadius = s.bounceBlurRadius;
    EXPECT_TRUE(q == s);
    // Never below one sample, step or pixel where the full frame has any; 0 samples stay 0.
    s.samples = 1;
    s.bounceSamples = 1;
    s.shadowSteps = 1;
    s.previewScale = 0.1f;
    const Settings tiny = movingCameraSettings(s);
    EXPECT_EQ(tiny.samples, 1);
    EXPECT_EQ(tiny.bounceSamples, 1);
    EXPECT_EQ(tiny.shadowSteps, 1);
    EXPECT_EQ(tiny.occlusionBlurRadius, 1);
    s.samples = 0;
    EXPECT_EQ(movingCameraSettings(s).samples, 0);
    EXPECT_EQ(previewExtent(s, 1280), 128);
    EXPECT_EQ(previewExtent(s, 5), 1);
    s.previewScale = 0.5f;
    EXPECT_EQ(previewExtent(s, 1280), 640);
    EXPECT_EQ(previewExtent(s, 721), 361);
    EXPECT_THROW(findParameter("preview.scale")->set(s, "0"), std::invalid_argument);
}

} // namespace
} // namespace semshade
