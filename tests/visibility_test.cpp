// The fifth region flag, `visible`: a hidden compartment's instances (and its descendants',
// unless one sets visible again) are dropped from the G-buffer; presets keep the flag.
#include "TestDevice.hpp"
#include "preset/Preset.hpp"
#include "render/Renderer.hpp"
#include "scene/RegionLevels.hpp"
#include "shared/frame_layout.h"
#include "shared/gbuffer_types.h"

#include <gtest/gtest.h>
#include <set>

namespace semshade {
namespace {

// plasma; virion ⊃ envelope, capsid ⊃ genome; one two-atom molecule per node, side by side
// along x so no instance hides another.
Scene sideBySideScene() {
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

// Instance id of every pixel.
std::vector<uint32_t> instanceIds(Renderer& r, const Scene& scene) {
    CameraSpec spec;
    spec.distance = 80.0;
    const Camera cam = makeCamera(scene, spec, 160, 48);
    r.render(cam, FrameSize::of(160, 48), {"id"});
    const io::Image id = r.readAov("id");
    std::vector<uint32_t> out(id.pixelCount());
    for (size_t i = 0; i < out.size(); ++i)
        out[i] = id.uints[2 * i];
    return out;
}

std::set<uint32_t> present(const std::vector<uint32_t>& ids) {
    std::set<uint32_t> s(ids.begin(), ids.end());
    s.erase(SEMSHADE_BACKGROUND);
    return s;
}

TEST(Visibility, HiddenCompartmentLeavesTheIdBufferAndNothingElseChanges) {
    const Scene scene = sideBySideScene();
    Renderer r(test::device(), scene);
    const std::vector<uint32_t> all = instanceIds(r, scene);
    ASSERT_EQ(present(all), (std::set<uint32_t>{0, 1, 2, 3, 4}));

    // Hiding virion/capsid hides its own instance (3) and the inherited genome (4).
    Settings s;
    s.regionFlags["virion/capsid"].visible = false;
    r.setSettings(s);
    const std::vector<uint32_t> hidden = instanceIds(r, scene);
    EXPECT_EQ(present(hidden), (std::set<uint32_t>{0, 1, 2}));
    for (size_t i = 0; i < all.size(); ++i) {
        if (all[i] == 3 || all[i] == 4)
            EXPECT_EQ(hidden[i], SEMSHADE_BACKGROUND) << "pixel " << i;
        else
            EXPECT_EQ(hidden[i], all[i]) << "pixel " << i; // the others are drawn exactly as before
    }

    // A child may set visible again under a hidden parent.
    s.regionFlags["virion/capsid/genome"].visible = true;
    r.setSettings(s);
    EXPECT_EQ(present(instanceIds(r, scene)), (std::set<uint32_t>{0, 1, 2, 4}));

    // Everything hidden: an empty frame, not an error.
    Settings none;
    none.regionFlags["plasma"].visible = false;
    none.regionFlags["virion"].visible = false;
    r.setSettings(none);
    EXPECT_TRUE(present(instanceIds(r, scene)).empty());

    r.setSettings(Settings{});
    EXPECT_EQ(instanceIds(r, scene), all);
}

TEST(Visibility, PresetsKeepTheFlagAndRejectBadValues) {
    const Settings s = parsePreset(
        R"({"version":1,"regions":{"virion/capsid":{"visible":false,"casts_shadow":true}}})", "v.json");
    ASSERT_TRUE(s.regionFlags.count("virion/capsid"));
    EXPECT_EQ(s.regionFlags.at("virion/capsid").visible, std::optional<bool>(false));
    const std::string once = presetToJson(s);
    EXPECT_NE(once.find("\"visible\": false"), std::string::npos) << once;
    const Settings again = parsePreset(once, "again.json");
    EXPECT_EQ(again.regionFlags.at("virion/capsid").visible, std::optional<bool>(false));
    EXPECT_EQ(presetToJson(again), once);
    // visible alone is not an empty override.
    RegionFlagOverrides o;
    o.visible = true;
    EXPECT_FALSE(o.empty());

    const auto message = [](const std::string& text) {
        try {
            parsePreset(text, "v.json");
        } catch (const std::invalid_argument& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message(R"({"version":1,"regions":{"a":{"visible":"no"}}})").find("v.json: /regions/a/visible"),
              std::string::npos);
    EXPECT_NE(message(R"({"version":1,"regions":{"a":{"visibel":false}}})").find("visible"),
              std::string::npos);
}

} // namespace
} // namespace semshade
