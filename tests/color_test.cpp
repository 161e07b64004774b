// Colour schemes against independent truth: published Oklab values of the sRGB primaries, the
// sRGB transfer function at 0.5, palette codes as the schemes' sources give them, the
// multiscale tables' rules (t = 0 is level k, t = 1 level k+1, linear in Oklab between, a
// parent's children share its hue), region colours inherited by path, and the G-buffer's
// per-atom multiscale scale against a double-precision host computation.
#include "TestDevice.hpp"
#include "io/Srgb.hpp"
#include "preset/Preset.hpp"
#include "render/Renderer.hpp"
#include "scene/ColorSchemes.hpp"
#include "scene/ColorSpace.hpp"
#include "scene/MultiscaleColors.hpp"
#include "scene/Palettes.hpp"
#include "shared/gbuffer_types.h"

#include <cmath>
#include <gtest/gtest.h>
#include <random>

namespace semshade {
namespace {

using color::fromHex;

Rgb linearOfHex(uint32_t rgb) {
    return {float(io::srgbToLinear(double(rgb >> 16 & 0xff) / 255.0)),
            float(io::srgbToLinear(double(rgb >> 8 & 0xff) / 255.0)),
            float(io::srgbToLinear(double(rgb & 0xff) / 255.0))};
}

TEST(ColorSpace, SrgbAndOklabMatchPublishedValues) {
    EXPECT_NEAR(io::srgbToLinear(0.5), std::pow(0.555 / 1.055, 2.4), 1e-15);
    EXPECT_NEAR(io::srgbToLinear(0.5), 0.2140411405, 1e-9);
    // Ottosson (2020): linear sRGB primaries and white in Oklab.
    struct Case {
        color::Linear rgb;
        double L, a, b;
    } cases[] = {{{1, 0, 0}, 0.627955, 0.224863, 0.125846},
                 {{0, 1, 0}, 0.866440, -0.233888, 0.179498},
                 {{0, 0, 1}, 0.452014, -0.032457, -0.311528},
                 {{1, 1, 1}, 1.0, 0.0, 0.0}};
    for (const Case& c : cases) {
        const color::Oklab lab = color::toOklab(c.rgb);
        EXPECT_NEAR(lab.L, c.L, 2e-6);
        EXPECT_NEAR(lab.a, c.a, 2e-6);
        EXPECT_NEAR(lab.b, c.b, 2e-6);
    }
}

TEST(ColorSpace, RoundTripsAndPolarForm) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < 1000; ++i) {
        const color::Linear c{u(rng), u(rng), u(rng)};
        const color::Linear back = color::toLinear(color::toOklab(color::toOklch(color::toOklab(c))));
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(back[size_t(k)], c[size_t(k)], 1e-6); // the published 10-digit matrices
    }
    const color::Oklch p = color::toOklch(color::Oklab{0.5, 0.0, 0.1});
    EXPECT_NEAR(p.C, 0.1, 1e-15);
    EXPECT_NEAR(p.h, 90.0, 1e-12);
    EXPECT_NEAR(color::toOklch(color::Oklab{0.5, -0.1, -0.1}).h, 225.0, 1e-12);
    // Every packed code decodes and re-encodes to itself.
    for (uint32_t v = 0; v < 256; ++v)
        EXPECT_EQ(color::packLinear(color::unpackLinear(packColor(uint8_t(v), 0, uint8_t(255 - v)))),
                  packColor(uint8_t(v), 0, uint8_t(255 - v)));
}

TEST(ColorSpace, ChromaClampKeepsHueAndLightnessAndIsTight) {
    for (double h = 0.0; h < 360.0; h += 15.0) {
        const color::Oklch c = color::clampChroma({0.7, 0.4, h});
        EXPECT_EQ(c.h, h);
        EXPECT_EQ(c.L, 0.7);
        EXPECT_TRUE(color::inGamut(color::toLinear(color::toOklab(c))));
        EXPECT_FALSE(color::inGamut(color::toLinear(color::toOklab(color::Oklch{c.L, c.C + 1e-6, h}))));
    }
}

TEST(Palettes, ElementAndResidueColoursAreTheSchemesOwn) {
    EXPECT_EQ(palette::elementColor("C"), fromHex(0x909090)); // Jmol CPK
    EXPECT_EQ(palette::elementColor("N"), fromHex(0x3050f8));
    EXPECT_EQ(palette::elementColor("O"), fromHex(0xff0d0d));
    EXPECT_EQ(palette::elementColor("S"), fromHex(0xffff30));
    EXPECT_EQ(palette::elementColor("P"), fromHex(0xff8000));
    EXPECT_EQ(palette::elementColor("H"), fromHex(0xffffff));
    EXPECT_EQ(palette::elementColor("Fe"), fromHex(0xe06633));
    EXPECT_EQ(palette::elementColor("ZN"), fromHex(0x7d80b0));
    EXPECT_EQ(palette::elementColor("Xx"), palette::kUnknownElement);
    EXPECT_EQ(palette::elementColor(""), palette::kUnknownElement);
    using R = palette::ResidueClass;
    EXPECT_EQ(palette::residueClass("ALA"), R::Hydrophobic);
    EXPECT_EQ(palette::residueClass("ser"), R::Polar);
    EXPECT_EQ(palette::residueClass("GLU"), R::Acidic);
    EXPECT_EQ(palette::residueClass("LYS"), R::Basic);
    EXPECT_EQ(palette::residueClass("DG"), R::Purine);
    EXPECT_EQ(palette::residueClass("U"), R::Pyrimidine);
    EXPECT_EQ(palette::residueClass("HOH"), R::Water);
    EXPECT_EQ(palette::residueClass("ATP"), R::Other);
    EXPECT_EQ(palette::residueClass(""), R::Unknown);
    // Okabe-Ito, as published.
    const auto cat = palette::categorical();
    EXPECT_EQ(cat[0], fromHex(0xe69f00));
    EXPECT_EQ(cat[1], fromHex(0x56b4e9));
    EXPECT_EQ(cat[2], fromHex(0x009e73));
    EXPECT_EQ(cat[4], fromHex(0x0072b2));
}

// a ⊃ b, and c: i0 (template 0) in a, i1 (1) in b, i2 (0) in c, i3 (2) in b.
Scene tinyScene() {
    Scene s;
    const int a = s.addNode("a");
    const int b = s.addNode("b", a);
    const int c = s.addNode("c");
    for (int k = 0; k < 3; ++k) {
        MoleculeTemplate t;
        t.name = "t" + std::to_string(k);
        t.atoms = {glm::vec4(0, 0, 0, 2.0f), glm::vec4(2.5f, 0, 0, 2.0f)};
        t.colors = {packColor(10, 20, 30), packColor(40, 50, 60)};
        if (k == 0) {
            t.elements = {"C", "O"};
            t.residueNames = {"ALA", "HOH"};
        }
        s.templates.push_back(t);
    }
    const int nodeOf[] = {a, b, c, b}, templateOf[] = {0, 1, 0, 2};
    for (int i = 0; i < 4; ++i) {
        Instance inst;
        inst.node = uint32_t(nodeOf[i]);
        inst.templateIndex = uint32_t(templateOf[i]);
        inst.position = glm::dvec3(-15.0 + 10.0 * i, 0.0, 0.0);
        s.instances.push_back(inst);
    }
    s.finalize();
    return s;
}

SceneColors colorsOf(const Scene& scene, const Settings& s) {
    return assignColors(scene, s, resolveRegionColors(scene, s));
}

TEST(ColorSchemes, EachSchemeGivesItsPaletteEntries) {
    const Scene scene = tinyScene();
    Settings s;
    EXPECT_EQ(colorsOf(scene, s), SceneColors{}); // scene: nothing replaced
    const auto pastel = palette::pastels();
    const auto cat = palette::categorical();

    s.colorScheme = ColorScheme::Hierarchy; // nodes a, b, c hold molecules: pastels 0, 1, 2
    EXPECT_EQ(colorsOf(scene, s).instanceColors,
              (std::vector<PackedColor>{pastel[0], pastel[1], pastel[2], pastel[1]}));
    s.colorScheme = ColorScheme::Chain; // by template
    EXPECT_EQ(colorsOf(scene, s).instanceColors, (std::vector<PackedColor>{cat[0], cat[1], cat[0], cat[2]}));
    s.colorScheme = ColorScheme::Entity; // the depth-1 compartment (a and c are shallower: themselves)
    EXPECT_EQ(colorsOf(scene, s).instanceColors, (std::vector<PackedColor>{cat[0], cat[1], cat[2], cat[1]}));

    s.colorScheme = ColorScheme::Element;
    SceneColors e = colorsOf(scene, s);
    EXPECT_TRUE(e.instanceColors.empty());
    ASSERT_EQ(e.atomColors.size(), 3u);
    EXPECT_EQ(e.atomColors[0], (std::vector<PackedColor>{fromHex(0x909090), fromHex(0xff0d0d)}));
    EXPECT_EQ(e.atomColors[1], (std::vector<PackedColor>(2, palette::kUnknownElement)));

    s.colorScheme = ColorScheme::Residue;
    e = colorsOf(scene, s);
    EXPECT_EQ(e.atomColors[0],
              (std::vector<PackedColor>{palette::residueClassColor(palette::ResidueClass::Hydrophobic),
                                        palette::residueClassColor(palette::ResidueClass::Water)}));
    EXPECT_EQ(e.atomColors[2][0], palette::residueClassColor(palette::ResidueClass::Unknown));

    s.colorScheme = ColorScheme::Uniform;
    s.uniformColor = linearOfHex(0x336699);
    EXPECT_EQ(colorsOf(scene, s).instanceColors, std::vector<PackedColor>(4, fromHex(0x336699)));
}

TEST(ColorSchemes, RegionColoursAreInheritedByPath) {
    const Scene scene = tinyScene();
    Settings s;
    s.colorScheme = ColorScheme::Chain;
    s.regionColors["a"] = linearOfHex(0xff0000);
    s.regionColors["nowhere"] = linearOfHex(0x00ff00);
    std::vector<std::string> unknown;
    const auto region = resolveRegionColors(scene, s, &unknown);
    EXPECT_EQ(unknown, std::vector<std::string>{"nowhere"});
    EXPECT_EQ(region,
              (std::vector<std::optional<PackedColor>>{fromHex(0xff0000), fromHex(0xff0000), std::nullopt}));
    const auto cat = palette::categorical();
    EXPECT_EQ(assignColors(scene, s, region).instanceColors,
              (std::vector<PackedColor>{fromHex(0xff0000), fromHex(0xff0000), cat[0], fromHex(0xff0000)}));
    // A child's own colour wins over its parent's; the scene scheme keeps unset regions' colours.
    s.regionColors["a/b"] = linearOfHex(0x0000ff);
    s.colorScheme = ColorScheme::Scene;
    EXPECT_EQ(colorsOf(scene, s).instanceColors,
              (std::vector<PackedColor>{fromHex(0xff0000), fromHex(0x0000ff), 0u, fromHex(0x0000ff)}));
}

TEST(ColorSchemes, PresetsKeepRegionColoursBesideFlags) {
    Settings s;
    s.colorScheme = ColorScheme::Multiscale;
    s.regionColors["virion/capsid"] = linearOfHex(0xf0e0c0);
    s.regionFlags["virion"].castsShadow = false;
    const Settings back = parsePreset(presetToJson(s), "test");
    EXPECT_EQ(back.colorScheme, ColorScheme::Multiscale);
    EXPECT_EQ(back.regionColors, s.regionColors);
    EXPECT_EQ(back.regionFlags, s.regionFlags); // a colour-only entry adds no flag entry
    EXPECT_THROW(parsePreset(R"({"version": 1, "regions": {"a": {"color": "red"}}})", "p"),
                 std::invalid_argument);
    EXPECT_THROW(parsePreset(R"({"version": 1, "color": {"scheme": "fancy"}})", "p"), std::invalid_argument);
}

double hueDistance(double a, double b) {
    const double d = std::fmod(std::abs(a - b), 360.0);
    return std::min(d, 360.0 - d);
}

TEST(MultiscaleColors, ChildrenShareTheirParentsHueAndDifferInLightness) {
    const Scene scene = tinyScene(); // levels: 0, 1 (depth of b), 2 molecules, 3 atoms
    const MultiscaleColors m(scene, std::vector<std::optional<PackedColor>>(scene.nodes.size()));
    // Level 0: a's subtree is one region with the first root colour, c the second.
    for (uint32_t i : {0u, 1u, 3u})
        EXPECT_EQ(m.regionColor(0, i).h, MultiscaleColors::rootColor(0).h);
    EXPECT_GT(hueDistance(m.regionColor(0, 0).h, m.regionColor(0, 2).h), 60.0);
    // Level 1: a splits into its own molecules (i0) and b (i1, i3): a's hue, lightness apart.
    const color::Oklch a0 = m.regionColor(0, 0), self = m.regionColor(1, 0), b = m.regionColor(1, 1);
    EXPECT_NEAR(self.h, a0.h, 1e-9);
    EXPECT_NEAR(b.h, a0.h, 1e-9);
    EXPECT_GT(std::abs(self.L - b.L), 0.1);
    EXPECT_EQ(m.regionColor(1, 3).L, b.L); // one region, one colour
    // Molecules: b's two templates split b's colour; c's one template keeps c's.
    const color::Oklch t1 = m.regionColor(2, 1), t2 = m.regionColor(2, 3);
    EXPECT_NEAR(t1.h, b.h, 1e-9);
    EXPECT_NEAR(t2.h, b.h, 1e-9);
    EXPECT_GT(std::abs(t1.L - t2.L), 0.1);
    EXPECT_EQ(m.regionColor(2, 2).L, m.regionColor(0, 2).L);
    // The atom level's table is the molecule's (the per-atom scale is the G-buffer's).
    EXPECT_EQ(m.regionColor(3, 1).L, t1.L);
}

TEST(MultiscaleColors, BlendIsLevelKAtZeroLevelK1AtOneAndLinearInOklab) {
    const Scene scene = tinyScene();
    MultiscaleColors m(scene, std::vector<std::optional<PackedColor>>(scene.nodes.size()));
    for (const double t : {0.0, 0.25, 0.5, 0.75, 1.0}) {
        LevelSelection sel;
        sel.levelK = 1;
        sel.levelK1 = 2;
        sel.t = float(t);
        std::vector<PackedColor> out;
        m.instanceColors(sel, out);
        ASSERT_EQ(out.size(), 4u);
        for (uint32_t i = 0; i < 4; ++i) {
            const color::Oklab k = color::toOklab(m.regionColor(1, i)),
                               k1 = color::toOklab(m.regionColor(2, i));
            if (t == 0.0) {
                EXPECT_EQ(out[i], color::packOklab(k));
            }
            if (t == 1.0) {
                EXPECT_EQ(out[i], color::packOklab(k1));
            }
            // The packed colour is within 8-bit rounding of the straight line between the two.
            const color::Oklab got = color::toOklab(color::unpackLinear(out[i]));
            EXPECT_NEAR(got.L, (1 - t) * k.L + t * k1.L, 4e-3) << "t " << t << " instance " << i;
            EXPECT_NEAR(got.a, (1 - t) * k.a + t * k1.a, 4e-3);
            EXPECT_NEAR(got.b, (1 - t) * k.b + t * k1.b, 4e-3);
        }
    }
    LevelSelection sel;
    sel.levelK = 2;
    sel.levelK1 = 3;
    sel.t = 0.3f;
    EXPECT_EQ(MultiscaleColors::atomWeight(sel, 3), 0.3f);
    sel.levelK = sel.levelK1 = 3;
    sel.t = 0.0f;
    EXPECT_EQ(MultiscaleColors::atomWeight(sel, 3), 1.0f);
    sel.levelK = sel.levelK1 = 1;
    EXPECT_EQ(MultiscaleColors::atomWeight(sel, 3), 0.0f);
}

TEST(MultiscaleColors, RegionColourSeedsItsSubtree) {
    const Scene scene = tinyScene();
    Settings s;
    s.regionColors["a"] = linearOfHex(0x2a9d8f);
    const MultiscaleColors m(scene, resolveRegionColors(scene, s));
    const color::Oklch seed = color::toOklch(color::toOklab(color::unpackLinear(fromHex(0x2a9d8f))));
    EXPECT_NEAR(m.regionColor(0, 1).h, seed.h, 1e-9);
    EXPECT_NEAR(m.regionColor(0, 1).L, seed.L, 1e-9);
    EXPECT_NEAR(m.regionColor(1, 1).h, seed.h, 1e-9); // b inherits a's colour: derived, not flat
    EXPECT_NE(m.regionColor(1, 1).L, seed.L);
}

// The G-buffer's atom-level scale against the same arithmetic in double: Oklab L, a, b of the
// instance colour times 1 + w (s − 1), i.e. linear RGB times its cube, scaled into the gamut.
PackedColor expectedAtomColour(PackedColor instance, float scale, float w) {
    const double f = 1.0 + double(w) * (double(scale) - 1.0);
    color::Linear c = color::unpackLinear(instance);
    double m = f * f * f;
    const double top = std::max({c[0], c[1], c[2]}) * m;
    if (top > 1.0) m /= top;
    for (double& v : c)
        v *= m;
    return color::packLinear(c);
}

TEST(MultiscaleColors, GBufferScalesEachAtomOfTheInstanceColour) {
    const Scene scene = tinyScene();
    Renderer r(test::device(), scene);
    Settings s;
    s.colorScheme = ColorScheme::Multiscale;
    s.levels = {2, 3}; // molecules, atoms
    s.thresholds = {60.0f, 20.0f};
    s.mode = ShadingMode::Flat;
    r.setSettings(s);
    CameraSpec spec;
    spec.distance = 40.0; // t = 0.5
    const Camera cam = makeCamera(scene, spec, 160, 48);
    const FrameStats st = r.render(cam, FrameSize::of(160, 48), {"albedo", "id"});
    ASSERT_EQ(st.levels.levelK1, 3);
    const float w = MultiscaleColors::atomWeight(st.levels, 3);
    ASSERT_GT(w, 0.2f);
    ASSERT_LT(w, 0.8f);
    MultiscaleColors m(scene, std::vector<std::optional<PackedColor>>(scene.nodes.size()));
    std::vector<PackedColor> instanceColour;
    m.instanceColors(st.levels, instanceColour);
    const io::Image albedo = r.readAov("albedo"), id = r.readAov("id");
    int checked = 0, oxygen = 0;
    for (size_t p = 0; p < id.pixelCount(); ++p) {
        const uint32_t inst = id.uints[2 * p], atom = id.uints[2 * p + 1];
        if (inst == SEMSHADE_BACKGROUND) continue;
        const MoleculeTemplate& t = scene.templates[scene.instances[inst].templateIndex];
        const float scale = MultiscaleColors::elementScale(atom < t.elements.size() ? t.elements[atom] : "");
        const PackedColor want = expectedAtomColour(instanceColour[inst], scale, w);
        for (int ch = 0; ch < 3; ++ch) {
            const int got =
                int(std::lround(io::linearToSrgb(double(albedo.floats[3 * p + size_t(ch)])) * 255.0));
            EXPECT_NEAR(got, int(want >> (8 * ch) & 0xff), 1) << "pixel " << p << " channel " << ch;
        }
        ++checked;
        if (scale != 1.0f) ++oxygen; // template 0's second atom: scaled, not just copied
    }
    EXPECT_GT(checked, 200);
    EXPECT_GT(oxygen, 30);
}

} // namespace
} // namespace semshade
