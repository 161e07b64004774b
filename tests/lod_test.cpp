// Level of detail: the k-means sphere sets against their definition (recomputed here in
// double from the members), region ids that never depend on the level drawn, and the image
// difference at a switch between two levels, bounded tightly enough that wrong cluster radii
// fail it. The G-buffer of a coarse level is checked against the exact ray-sphere reference in
// gbuffer_test.cpp (CoarseLevelsMatchTheReferenceOfTheirSpheres).
#include "TestDevice.hpp"
#include "render/Renderer.hpp"
#include "scene/LodSpheres.hpp"
#include "scene/ProceduralMolecule.hpp"
#include "scene/SceneSource.hpp"
#include "shared/regions.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <random>
#include <set>

namespace semshade {
namespace {

double linear(uint32_t c, int ch) {
    const double v = double(c >> (8 * ch) & 255u) / 255.0;
    return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

TEST(Lod, LevelsAreKMeansClustersOfTheAtoms) {
    ProceduralSpec spec;
    spec.massDa = 30000.0;
    MoleculeTemplate t = makeProceduralMolecule("protein", spec);
    for (size_t i = 0; i < t.colors.size(); ++i) // two colours, so the mean colour is tested
        if (t.atoms[i].x > 0) t.colors[i] = packColor(230, 40, 10);
    const size_t n = t.atoms.size();
    ASSERT_GT(n, 1000u);
    const TemplateLod lod = buildTemplateLod(t);
    ASSERT_EQ(lod.levels.size(), 3u);
    float previousRadius = 0.0f;
    for (size_t l = 0; l < 3; ++l) {
        SCOPED_TRACE("level " + std::to_string(l + 1));
        const LodLevel& L = lod.levels[l];
        const size_t target = size_t(std::ceil(double(n) / std::pow(4.0, double(l + 1))));
        const size_t k = L.spheres.size();
        EXPECT_LE(k, target);
        EXPECT_GE(k, target * 9 / 10) << "k-means lost many clusters";
        ASSERT_EQ(L.colors.size(), k);
        ASSERT_EQ(L.atom.size(), k);
        ASSERT_EQ(L.clusterOf.size(), n);
        std::vector<std::vector<uint32_t>> members(k);
        for (uint32_t a = 0; a < n; ++a) {
            ASSERT_LT(L.clusterOf[a], k);
            members[L.clusterOf[a]].push_back(a);
        }
        double radiusSum = 0.0;
        for (size_t c = 0; c < k; ++c) {
            ASSERT_FALSE(members[c].empty()) << "cluster " << c;
            glm::dvec3 centre(0.0), rgb(0.0);
            for (uint32_t a : members[c]) {
                centre += glm::dvec3(glm::vec3(t.atoms[a]));
                rgb += glm::dvec3(linear(t.colors[a], 0), linear(t.colors[a], 1), linear(t.colors[a], 2));
            }
            centre /= double(members[c].size());
            rgb /= double(members[c].size());
            const glm::dvec3 got(glm::vec3(L.spheres[c]));
            EXPECT_LT(glm::length(got - centre), 1e-3) << "centre of cluster " << c;
            // Radius: the sphere holding the members' volume, at most their bounding sphere.
            double volume = 0.0, bound = 0.0;
            double nearest = 1e30;
            for (uint32_t a : members[c]) {
                const double d = glm::length(glm::dvec3(glm::vec3(t.atoms[a])) - centre);
                volume += 4.0 / 3.0 * M_PI * std::pow(double(t.atoms[a].w), 3.0);
                bound = std::max(bound, d + t.atoms[a].w);
                nearest = std::min(nearest, d);
            }
            EXPECT_NEAR(L.spheres[c].w, std::min(std::cbrt(volume * 3.0 / (4.0 * M_PI)), bound), 1e-3)
                << "cluster " << c;
            // The representative: a member nearest the centre (lattice atoms tie within rounding).
            ASSERT_EQ(L.clusterOf[L.atom[c]], c) << "representative of cluster " << c << " is no member";
            EXPECT_NEAR(glm::length(glm::dvec3(glm::vec3(t.atoms[L.atom[c]])) - centre), nearest, 1e-4)
                << "representative of cluster " << c;
            for (int ch = 0; ch < 3; ++ch) {
                const double srgb = double(L.colors[c] >> (8 * ch) & 255u) / 255.0;
                EXPECT_NEAR(linear(L.colors[c], ch), rgb[ch], 0.01 + 0.02 * srgb)
                    << "colour of cluster " << c;
            }
            radiusSum += L.spheres[c].w;
        }
        EXPECT_NEAR(L.typicalRadius, radiusSum / double(k), 1e-3);
        EXPECT_GT(L.typicalRadius, previousRadius) << "levels must get coarser";
        previousRadius = L.typicalRadius;
        // A converged k-means: (almost) every atom belongs to its nearest centre.
        size_t nearestOwn = 0;
        for (uint32_t a = 0; a < n; ++a) {
            const glm::vec3 p(t.atoms[a]);
            float best = 1e30f;
            size_t bestC = 0;
            for (size_t c = 0; c < k; ++c) {
                const float d = glm::length(glm::vec3(L.spheres[c]) - p);
                if (d < best) best = d, bestC = c;
            }
            nearestOwn += bestC == L.clusterOf[a] ? 1 : 0;
        }
        EXPECT_GE(double(nearestOwn), 0.97 * double(n));
    }
    // Deterministic: a second build is bit-identical.
    const TemplateLod again = buildTemplateLod(t);
    for (size_t l = 0; l < 3; ++l) {
        EXPECT_TRUE(again.levels[l].spheres == lod.levels[l].spheres);
        EXPECT_TRUE(again.levels[l].clusterOf == lod.levels[l].clusterOf);
        EXPECT_TRUE(again.levels[l].colors == lod.levels[l].colors);
    }
    // Small templates: a lipid's two spheres become one; one atom has no coarser level.
    const TemplateLod lipid =
        buildTemplateLod(makeLipid("lipid", packColor(200, 200, 60), packColor(90, 90, 90)));
    ASSERT_EQ(lipid.levels.size(), 1u);
    EXPECT_EQ(lipid.levels[0].spheres.size(), 1u);
    MoleculeTemplate one;
    one.atoms = {glm::vec4(1, 2, 3, 1.5f)};
    one.colors = {packColor(1, 2, 3)};
    EXPECT_TRUE(buildTemplateLod(one).levels.empty());
}

// ---- Renders through the whole pipeline ----

struct Shot {
    io::Image final, id, region, regionNext;
    FrameStats stats;
};

Shot shoot(Renderer& r, const Camera& cam, int W, int H) {
    Shot s;
    s.stats = r.render(cam, FrameSize::of(W, H), {"final", "id", "region", "region-next"});
    s.final = r.readAov("final");
    s.id = r.readAov("id");
    s.region = r.readAov("region");
    s.regionNext = r.readAov("region-next");
    return s;
}

/// Region of a pixel from its instance (and atom) alone: what label_regions must produce.
uint32_t expectedRegion(const Renderer& r, int level, uint32_t instance, uint32_t atom) {
    const uint32_t region = r.levels().instanceRegion(level, instance);
    return region == RegionLevels::kAtomLevel ? semshade_atom_region(instance, atom) : region;
}

void expectRegionsFromInstances(const Renderer& r, const Shot& s, const std::string& what) {
    const int k = s.stats.levels.levelK, k1 = s.stats.levels.levelK1;
    size_t wrong = 0;
    for (size_t i = 0; i < s.region.pixelCount(); ++i) {
        const uint32_t inst = s.id.uints[2 * i], atom = s.id.uints[2 * i + 1];
        if (inst == SEMSHADE_BACKGROUND) continue;
        wrong += s.region.uints[i] != expectedRegion(r, k, inst, atom);
        wrong += s.regionNext.uints[i] != expectedRegion(r, k1, inst, atom);
    }
    EXPECT_EQ(wrong, 0u) << what << ": region ids not those of the pixel's instance";
}

TEST(Lod, RegionIdsDoNotDependOnTheLevelDrawn) {
    const Scene scene = loadScene("builtin:hiv?scale=0.3&seed=5");
    Renderer r(test::device(), scene);
    const int W = 320, H = 180;
    const auto& thresholds = r.levels().thresholds();
    const int atomIndex = int(thresholds.size()) - 1;
    // One view at each level alone (exactly at its threshold), plus one blending the
    // molecule level with the atom level.
    std::vector<double> distances(thresholds.begin(), thresholds.end());
    distances.push_back(0.5 * (thresholds[size_t(atomIndex)] + thresholds[size_t(atomIndex) - 1]));
    for (const double d : distances) {
        CameraSpec spec;
        spec.distance = d;
        spec.viewDir = {0.2, -0.3, -1.0};
        const Camera cam = makeCamera(scene, spec, W, H);
        Settings off;
        off.lodEnabled = false;
        r.setSettings(off);
        r.setLodForceLevel(-1);
        const Shot atoms = shoot(r, cam, W, H);
        const LevelSelection sel = atoms.stats.levels;
        const bool atomLevel = sel.levelK == r.levels().atomLevel() || sel.levelK1 == r.levels().atomLevel();
        const std::string view = "distance " + std::to_string(d) + " (levels " + std::to_string(sel.levelK) +
                                 ", " + std::to_string(sel.levelK1) + ")";
        expectRegionsFromInstances(r, atoms, view + ", LOD off");
        r.setSettings(Settings{}); // LOD on, the default
        for (int force : {-1, 1, 2, 3}) {
            r.setLodForceLevel(force);
            const Shot lod = shoot(r, cam, W, H);
            const std::string what = view + ", LOD level " + (force < 0 ? "auto" : std::to_string(force));
            expectRegionsFromInstances(r, lod, what);
            const GBufferStats& g = lod.stats.gbuffer;
            if (atomLevel) {
                // Atoms are regions here: no coarse level may be drawn, every id is unchanged.
                EXPECT_EQ(g.instancesAtLevel[0], g.visibleInstances) << what;
                EXPECT_TRUE(lod.id.uints == atoms.id.uints) << what;
                EXPECT_TRUE(lod.region.uints == atoms.region.uints) << what;
                EXPECT_TRUE(lod.regionNext.uints == atoms.regionNext.uints) << what;
                continue;
            }
            if (force > 0) {
                EXPECT_LT(g.instancesAtLevel[0], g.visibleInstances) << what;
            }
            if (force != -1) continue;
            // The automatic choice moves silhouettes by about a pixel: every region a pixel
            // shows must be shown within 2 pixels of it with atoms drawn.
            size_t far = 0, differ = 0;
            for (int y = 0; y < H; ++y)
                for (int x = 0; x < W; ++x) {
                    const size_t i = size_t(y) * W + x;
                    if (lod.region.uints[i] == atoms.region.uints[i]) continue;
                    differ++;
                    bool near = false;
                    for (int dy = -2; dy <= 2 && !near; ++dy)
                        for (int dx = -2; dx <= 2 && !near; ++dx) {
                            const int xx = std::clamp(x + dx, 0, W - 1), yy = std::clamp(y + dy, 0, H - 1);
                            near = atoms.region.uints[size_t(yy) * W + xx] == lod.region.uints[i];
                        }
                    far += near ? 0 : 1;
                }
            std::printf("%s: %zu of %d pixels change region (%zu farther than 2 px)\n", what.c_str(), differ,
                        W * H, far);
            EXPECT_LE(far, size_t(W * H) / 1000) << what;
            EXPECT_LE(differ, size_t(W * H) / 20) << what;
        }
    }
}

// A slab of copies of one protein facing the camera, alternating between two compartments so
// semantic occlusion, bounce and shadows all see region borders.
Scene proteinSlab(double atomVolume) {
    Scene s;
    const int a = s.addNode("a", -1, packColor(200, 120, 80));
    const int b = s.addNode("b", -1, packColor(80, 140, 220));
    ProceduralSpec spec;
    spec.massDa = 60000.0;
    spec.atomVolume = atomVolume;
    spec.color = packColor(220, 190, 120);
    s.templates.push_back(makeProceduralMolecule("protein", spec));
    std::mt19937 rng(3);
    std::normal_distribution<double> g(0.0, 1.0);
    const double pitch = 2.1 * s.templates[0].boundsRadius;
    for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 8; ++x) {
            Instance inst;
            inst.node = uint32_t((x + y) % 2 ? a : b);
            inst.position = glm::dvec3((x - 3.5) * pitch, (y - 2) * pitch, 0.3 * pitch * g(rng));
            inst.rotation = glm::normalize(glm::dquat(g(rng), g(rng), g(rng), g(rng)));
            s.instances.push_back(inst);
        }
    s.finalize();
    return s;
}

struct ImageDifference {
    double rmse = 0.0, p99 = 0.0; ///< display values in [0, 1], over pixels either image covers
};

/// Gaussian low pass (σ in pixels) of a 3-channel image, edges clamped.
std::vector<double> lowPass(const io::Image& img, double sigma) {
    const int W = img.width, H = img.height, R = int(std::ceil(3.0 * sigma));
    std::vector<double> w(size_t(2 * R + 1));
    double sum = 0.0;
    for (int k = -R; k <= R; ++k)
        sum += w[size_t(k + R)] = std::exp(-0.5 * k * k / (sigma * sigma));
    for (auto& x : w)
        x /= sum;
    std::vector<double> a(img.floats.begin(), img.floats.end()), b(a.size());
    for (int pass = 0; pass < 2; ++pass) {
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x)
                for (int c = 0; c < 3; ++c) {
                    double v = 0.0;
                    for (int k = -R; k <= R; ++k) {
                        const int xx = pass == 0 ? std::clamp(x + k, 0, W - 1) : x;
                        const int yy = pass == 1 ? std::clamp(y + k, 0, H - 1) : y;
                        v += w[size_t(k + R)] * a[(size_t(yy) * W + xx) * 3 + c];
                    }
                    b[(size_t(y) * W + x) * 3 + c] = v;
                }
        std::swap(a, b);
    }
    return a;
}

/// The difference of two frames as seen a little out of focus (σ = 1 px): single pixels
/// flipping between a sphere and what lies behind it (aliasing, which any sub-pixel camera
/// move causes as well) average out, while molecules that swell, thin, open holes or change
/// colour do not. Over the pixels either frame covers, dilated by the blur.
ImageDifference difference(const Shot& a, const Shot& b) {
    const double sigma = 1.0;
    const std::vector<double> fa = lowPass(a.final, sigma), fb = lowPass(b.final, sigma);
    const int W = a.final.width, H = a.final.height;
    std::vector<double> worst;
    double sq = 0.0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            bool covered = false;
            for (int dy = -2; dy <= 2 && !covered; ++dy)
                for (int dx = -2; dx <= 2 && !covered; ++dx) {
                    const size_t j =
                        size_t(std::clamp(y + dy, 0, H - 1)) * W + size_t(std::clamp(x + dx, 0, W - 1));
                    covered =
                        a.id.uints[2 * j] != SEMSHADE_BACKGROUND || b.id.uints[2 * j] != SEMSHADE_BACKGROUND;
                }
            if (!covered) continue;
            const size_t i = size_t(y) * W + x;
            double e = 0.0;
            for (int c = 0; c < 3; ++c) {
                const double d = fa[3 * i + c] - fb[3 * i + c];
                sq += d * d / 3.0;
                e = std::max(e, std::abs(d));
            }
            worst.push_back(e);
        }
    ImageDifference r;
    if (worst.empty()) return r;
    r.rmse = std::sqrt(sq / double(worst.size()));
    std::sort(worst.begin(), worst.end());
    r.p99 = worst[size_t(0.99 * double(worst.size() - 1))];
    return r;
}

struct SwitchDifference {
    ImageDifference pop;   ///< level L against L + 1
    ImageDifference moved; ///< level L against itself after a half-pixel camera move
};

/// The image change when every instance switches from level L to L + 1, at the distance where
/// the automatic choice switches them: L + 1's typical radius (of the fitted build, so a bad
/// build is judged where a good one switches) projects to lod.pixels at the slab's nearest
/// depth. For scale, the change the same frame sees when the camera moves half a pixel: what
/// any camera motion shows anyway (aliasing, the per-pixel sample rotation).
std::vector<SwitchDifference> switchDifferences(const Scene& scene, const LodBuildOptions& build) {
    Renderer r(test::device(), scene);
    r.gbufferPass().setScene(scene, build);
    const Settings settings; // the default lod.pixels
    r.setSettings(settings);
    const TemplateLod fitted = buildTemplateLod(scene.templates[0]);
    const int W = 320, H = 200;
    std::vector<SwitchDifference> out;
    for (size_t L = 0; L < fitted.levels.size(); ++L) {
        CameraSpec spec;
        const double tanHalf = std::tan(0.5 * spec.fovYDegrees * M_PI / 180.0);
        const double nearest =
            0.5 * H * double(fitted.levels[L].typicalRadius) / (double(settings.lodPixels) * tanHalf);
        spec.distance = nearest + scene.templates[0].boundsRadius;
        const Camera cam = makeCamera(scene, spec, W, H);
        r.setLodForceLevel(-1);
        CameraSpec nearer = spec, farther = spec;
        *nearer.distance *= 0.97;
        *farther.distance *= 1.03;
        const FrameStats closeUp = r.render(makeCamera(scene, nearer, W, H), FrameSize::of(W, H));
        const FrameStats away = r.render(makeCamera(scene, farther, W, H), FrameSize::of(W, H));
        if (build.radiusScale == 1.0f) {
            EXPECT_GT(closeUp.gbuffer.instancesAtLevel[L], 0u)
                << "level " << L << " is not drawn before the switch";
            EXPECT_GT(away.gbuffer.instancesAtLevel[L + 1], 0u)
                << "level " << L + 1 << " is not drawn after it";
        }
        SwitchDifference d;
        r.setLodForceLevel(int(L));
        const Shot before = shoot(r, cam, W, H);
        r.setLodForceLevel(int(L) + 1);
        d.pop = difference(before, shoot(r, cam, W, H));
        Camera moved = cam;
        const double step = 0.5 * 2.0 * tanHalf * cam.distance / H;
        moved.position += step * cam.right;
        moved.target += step * cam.right;
        r.setLodForceLevel(int(L));
        d.moved = difference(before, shoot(r, moved, W, H));
        std::printf(
            "radius x%.2f, level %zu -> %zu at %.0f A: RMSE %.4f, 99th percentile %.4f (half-pixel move: "
            "%.4f, %.4f)\n",
            build.radiusScale, L, L + 1, *spec.distance, d.pop.rmse, d.pop.p99, d.moved.rmse, d.moved.p99);
        out.push_back(d);
    }
    return out;
}

// The bound on a switch, in display values seen slightly out of focus (difference()).
constexpr double kMaxPopRmse = 0.05, kMaxPopP99 = 0.17;

TEST(Lod, SwitchingLevelsDoesNotPop) {
    for (double atomVolume : {20.0, 300.0}) { // heavy atoms; the plasma's coarse stand-ins
        SCOPED_TRACE("atom volume " + std::to_string(atomVolume));
        const Scene scene = proteinSlab(atomVolume);
        const auto good = switchDifferences(scene, {});
        ASSERT_EQ(good.size(), 3u);
        for (size_t L = 0; L < good.size(); ++L) {
            EXPECT_LE(good[L].pop.rmse, kMaxPopRmse) << "level " << L << " -> " << L + 1;
            EXPECT_LE(good[L].pop.p99, kMaxPopP99) << "level " << L << " -> " << L + 1;
            // No larger than what a half-pixel camera move changes anyway.
            EXPECT_LE(good[L].pop.rmse, good[L].moved.rmse) << "level " << L << " -> " << L + 1;
        }
        // Clusters 30% too thin (holes) or 50% too fat (swollen molecules) must fail the bound.
        for (float scale : {0.7f, 1.5f}) {
            LodBuildOptions bad;
            bad.radiusScale = scale;
            bool exceeded = false;
            for (const auto& d : switchDifferences(scene, bad))
                exceeded = exceeded || d.pop.rmse > kMaxPopRmse || d.pop.p99 > kMaxPopP99;
            EXPECT_TRUE(exceeded) << "radius x" << scale
                                  << " passes the bound: it cannot tell good from bad LOD";
        }
    }
}

// The scene's levels come from tasks on the task system; each must equal its template's own
// levels built alone, whatever ran beside it.
TEST(Lod, SceneLevelsEqualEachTemplateBuiltAlone) {
    Scene scene;
    for (uint32_t k = 0; k < 6; ++k) {
        ProceduralSpec spec;
        spec.massDa = 20000.0 + 15000.0 * k;
        spec.seed = 40 + k;
        spec.subunits = 1 + int(k % 3);
        scene.templates.push_back(makeProceduralMolecule("t" + std::to_string(k), spec));
    }
    const std::vector<TemplateLod> all = buildSceneLod(scene, {}, nullptr);
    ASSERT_EQ(all.size(), scene.templates.size());
    for (size_t t = 0; t < all.size(); ++t) {
        const TemplateLod alone = buildTemplateLod(scene.templates[t], {});
        ASSERT_EQ(all[t].levels.size(), alone.levels.size()) << t;
        for (size_t l = 0; l < alone.levels.size(); ++l) {
            const LodLevel &a = all[t].levels[l], &b = alone.levels[l];
            EXPECT_EQ(a.spheres, b.spheres) << t << " level " << l;
            EXPECT_EQ(a.colors, b.colors) << t << " level " << l;
            EXPECT_EQ(a.atom, b.atom) << t << " level " << l;
            EXPECT_EQ(a.clusterOf, b.clusterOf) << t << " level " << l;
            EXPECT_EQ(a.typicalRadius, b.typicalRadius) << t << " level " << l;
        }
    }
}

} // namespace
} // namespace semshade
