// Scenes: procedural molecules, the packer, builtin:hiv and scene files.
#include "TestDevice.hpp"
#include "render/Camera.hpp"
#include "render/Renderer.hpp"
#include "scene/CellpackRecipe.hpp"
#include "scene/HivScene.hpp"
#include "scene/Packer.hpp"
#include "scene/ProceduralMolecule.hpp"
#include "scene/RecipeStandIns.hpp"
#include "scene/SceneFile.hpp"
#include "scene/SceneSource.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <map>
#include <set>
#include <string>
#include <unistd.h>
#include <unordered_map>

using namespace semshade;

namespace {

const std::filesystem::path kScenes = std::filesystem::path(SEMSHADE_SOURCE_DIR) / "tests/data/scenes";

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const std::exception& e) {
        return e.what();
    }
    return "(no error)";
}

struct WorldAtom {
    glm::dvec3 p;
    double r;
    uint32_t instance;
};

std::vector<WorldAtom> worldAtoms(const Scene& s, const std::function<bool(const Instance&)>& keep = {}) {
    std::vector<WorldAtom> out;
    for (size_t i = 0; i < s.instances.size(); ++i) {
        const Instance& inst = s.instances[i];
        if (keep && !keep(inst)) continue;
        const glm::dmat3 m = glm::mat3_cast(inst.rotation);
        for (const auto& a : s.templates[inst.templateIndex].atoms)
            out.push_back({inst.position + m * glm::dvec3(a), double(a.w), uint32_t(i)});
    }
    return out;
}

// Deepest interpenetration (Å) between atoms of different instances: r1 + r2 − distance.
double worstOverlap(const std::vector<WorldAtom>& atoms, double cell = 8.0) {
    struct KeyHash {
        size_t operator()(const glm::ivec3& k) const {
            return size_t(k.x) * 73856093u ^ size_t(k.y) * 19349663u ^ size_t(k.z) * 83492791u;
        }
    };
    std::unordered_map<glm::ivec3, std::vector<uint32_t>, KeyHash> grid;
    for (uint32_t i = 0; i < atoms.size(); ++i)
        grid[glm::ivec3(glm::floor(atoms[i].p / cell))].push_back(i);
    double worst = 0.0;
    for (uint32_t i = 0; i < atoms.size(); ++i) {
        const glm::ivec3 c(glm::floor(atoms[i].p / cell));
        for (int x = -1; x <= 1; ++x)
            for (int y = -1; y <= 1; ++y)
                for (int z = -1; z <= 1; ++z) {
                    const auto it = grid.find(c + glm::ivec3(x, y, z));
                    if (it == grid.end()) continue;
                    for (const uint32_t j : it->second) {
                        if (j <= i || atoms[j].instance == atoms[i].instance) continue;
                        worst =
                            std::max(worst, atoms[i].r + atoms[j].r - glm::length(atoms[i].p - atoms[j].p));
                    }
                }
    }
    return worst;
}

bool sameScene(const Scene& a, const Scene& b, std::string* why) {
    const auto fail = [&](const std::string& w) {
        if (why) *why = w;
        return false;
    };
    if (a.nodes.size() != b.nodes.size()) return fail("node count");
    for (size_t i = 0; i < a.nodes.size(); ++i) {
        const int j = b.findNode(a.path(int(i)));
        if (j < 0) return fail("missing node " + a.path(int(i)));
        if (a.nodes[i].color != b.nodes[size_t(j)].color) return fail("node colour " + a.path(int(i)));
    }
    if (a.templates.size() != b.templates.size()) return fail("template count");
    for (size_t t = 0; t < a.templates.size(); ++t) {
        const auto &x = a.templates[t], &y = b.templates[t];
        if (x.name != y.name) return fail("template name " + x.name);
        if (x.atoms != y.atoms) return fail("atoms of " + x.name);
        if (x.colors != y.colors) return fail("colours of " + x.name);
        if (x.elements != y.elements) return fail("elements of " + x.name);
    }
    if (a.instances.size() != b.instances.size()) return fail("instance count");
    for (size_t i = 0; i < a.instances.size(); ++i) {
        const auto &x = a.instances[i], &y = b.instances[i];
        if (x.templateIndex != y.templateIndex || a.path(int(x.node)) != b.path(int(y.node)) ||
            x.position != y.position || x.rotation != y.rotation || x.color != y.color)
            return fail("instance " + std::to_string(i));
    }
    return true;
}

// The default builtin:hiv, built once for the tests that need it.
struct DefaultHiv {
    Scene scene;
    HivReport report;
    double seconds = 0.0;
};
const DefaultHiv& defaultHiv() {
    static const DefaultHiv hiv = [] {
        DefaultHiv h;
        const auto t0 = std::chrono::steady_clock::now();
        h.scene = makeHivScene({}, &h.report);
        h.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return h;
    }();
    return hiv;
}

} // namespace

// ---- procedural molecules ----

TEST(SceneProcedural, AtomCountAndSizeFollowMass) {
    EXPECT_NEAR(volumeFromMass(66500.0), 81796.0, 20.0); // 1.23 Å^3 per Da at 1.35 g/cm^3
    EXPECT_NEAR(radiusFromMass(66500.0), 26.9, 0.1);
    ProceduralSpec s;
    s.massDa = 66500.0;
    s.seed = 7;
    const MoleculeTemplate m = makeProceduralMolecule("albumin", s);
    EXPECT_EQ(m.atoms.size(), size_t(std::lround(volumeFromMass(66500.0) / kHeavyAtomVolume)));
    EXPECT_EQ(m.colors.size(), m.atoms.size());
    EXPECT_EQ(m.elements.size(), m.atoms.size());
    for (const auto& a : m.atoms) {
        EXPECT_GE(a.w, 1.5f);
        EXPECT_LE(a.w, 1.9f);
    }
    // Compact: bounding radius between the volume-equivalent radius and twice it.
    EXPECT_GT(m.boundsRadius, radiusFromMass(66500.0));
    EXPECT_LT(m.boundsRadius, 2.0 * radiusFromMass(66500.0));
    // Centred on its atoms.
    glm::dvec3 mean(0.0);
    for (const auto& a : m.atoms)
        mean += glm::dvec3(a);
    EXPECT_LT(glm::length(mean / double(m.atoms.size())), 1e-3);
    // Realistic density: nearest neighbours about 2.7 Å apart (20 Å^3 per atom), never stacked.
    double nearestSum = 0.0, nearestMin = 1e9;
    for (size_t i = 0; i < m.atoms.size(); i += 37) {
        double best = 1e9;
        for (size_t j = 0; j < m.atoms.size(); ++j)
            if (j != i)
                best = std::min(best, double(glm::length(glm::vec3(m.atoms[i]) - glm::vec3(m.atoms[j]))));
        nearestSum += best;
        nearestMin = std::min(nearestMin, best);
    }
    const double nearestMean = nearestSum / double((m.atoms.size() + 36) / 37);
    EXPECT_GT(nearestMean, 1.6);
    EXPECT_LT(nearestMean, 2.9);
    EXPECT_GT(nearestMin, 0.5);
}

TEST(SceneProcedural, DeterministicPerSeedAndEveryShapeBuilds) {
    ProceduralSpec s;
    s.massDa = 40000.0;
    s.seed = 3;
    EXPECT_EQ(makeProceduralMolecule("a", s).atoms, makeProceduralMolecule("b", s).atoms);
    ProceduralSpec t = s;
    t.seed = 4;
    EXPECT_NE(makeProceduralMolecule("a", s).atoms, makeProceduralMolecule("a", t).atoms);
    for (const MoleculeShape shape : {MoleculeShape::Globular, MoleculeShape::Sphere, MoleculeShape::Chain,
                                      MoleculeShape::Trinodular, MoleculeShape::YShaped}) {
        ProceduralSpec u = s;
        u.shape = shape;
        const auto m = makeProceduralMolecule(toString(shape), u);
        EXPECT_EQ(m.atoms.size(), proceduralAtomCount(u)) << toString(shape);
        EXPECT_EQ(parseMoleculeShape(toString(shape)), shape);
    }
    // Fibrinogen-like: 340 kDa, 450 Å long.
    ProceduralSpec f;
    f.massDa = 340000.0;
    f.shape = MoleculeShape::Trinodular;
    f.length = 450.0;
    const auto fib = makeProceduralMolecule("fibrinogen", f);
    float lo = 1e9f, hi = -1e9f;
    for (const auto& a : fib.atoms)
        lo = std::min(lo, a.x - a.w), hi = std::max(hi, a.x + a.w);
    EXPECT_NEAR(hi - lo, 450.0, 45.0);
    // Coarse spheres: fewer, larger, same volume.
    ProceduralSpec c = s;
    c.atomVolume = 160.0;
    const auto coarse = makeProceduralMolecule("coarse", c);
    EXPECT_EQ(coarse.atoms.size(), size_t(std::lround(volumeFromMass(40000.0) / 160.0)));
    EXPECT_NEAR(coarse.atoms[0].w / 1.7f, 2.0f, 0.25f); // radius × cbrt(160 / 20) = × 2
}

TEST(SceneProcedural, RejectsBadSpecs) {
    ProceduralSpec s;
    s.massDa = std::nan("");
    EXPECT_NE(errorOf([&] { validate(s); }).find("mass_da"), std::string::npos);
    s.massDa = 1e9;
    EXPECT_NE(errorOf([&] { validate(s); }).find("limit"), std::string::npos);
    s.massDa = 1e7;
    s.atomVolume = 1.0;
    EXPECT_NE(errorOf([&] { validate(s); }).find("atoms"), std::string::npos);
    EXPECT_NE(errorOf([] { parseMoleculeShape("cube"); }).find("known: globular"), std::string::npos);
    const auto lipid = makeLipid("lipid", packColor(1, 2, 3), packColor(4, 5, 6));
    EXPECT_EQ(lipid.atoms.size(), 2u);
}

// ---- packer ----

TEST(ScenePacker, BoxPackingHasNoOverlapsAndIsDeterministic) {
    const auto build = [](uint32_t seed) {
        Scene s;
        const int node = s.addNode("box");
        ProceduralSpec a;
        a.massDa = 30000.0;
        a.seed = 1;
        s.templates.push_back(makeProceduralMolecule("small", a));
        a.massDa = 150000.0;
        a.shape = MoleculeShape::YShaped;
        s.templates.push_back(makeProceduralMolecule("antibody", a));
        Packer packer(s);
        std::vector<PackRequest> reqs(2);
        for (int i = 0; i < 2; ++i) {
            reqs[size_t(i)].templateIndex = uint32_t(i);
            reqs[size_t(i)].node = uint32_t(node);
            reqs[size_t(i)].count = i == 0 ? 120 : 20;
            reqs[size_t(i)].volume = subtractVolume(boxVolume(glm::dvec3(-250.0), glm::dvec3(250.0)),
                                                    sphereVolume(glm::dvec3(0.0), 100.0));
        }
        Rng rng(seed);
        const auto out = packer.pack(reqs, rng);
        s.finalize();
        return std::make_pair(s, out);
    };
    const auto [scene, outcome] = build(5);
    ASSERT_EQ(outcome.size(), 2u);
    EXPECT_EQ(outcome[0].requested, 120);
    EXPECT_EQ(outcome[0].placed, 120); // ~6% by volume: everything fits
    EXPECT_EQ(outcome[1].placed, 20);
    EXPECT_EQ(scene.instances.size(), 140u);
    // Whole containment: every atom inside the box and outside the hole.
    for (const auto& a : worldAtoms(scene)) {
        EXPECT_LE(glm::length(glm::max(glm::abs(a.p) + a.r - 250.0, glm::dvec3(0.0))), 1e-6);
        EXPECT_GE(glm::length(a.p) - a.r, 100.0 - 1e-6);
    }
    EXPECT_LE(worstOverlap(worldAtoms(scene)), 0.0); // proxies enclose atoms: zero tolerance
    // Same seed → identical; other seed → different.
    const auto again = build(5).first;
    std::string why;
    EXPECT_TRUE(sameScene(scene, again, &why)) << why;
    EXPECT_FALSE(sameScene(scene, build(6).first, nullptr));
}

TEST(ScenePacker, ShellAndConeVolumesAndReportsShortfall) {
    Scene s;
    const int node = s.addNode("shell");
    ProceduralSpec a;
    a.massDa = 20000.0;
    s.templates.push_back(makeProceduralMolecule("p", a));
    s.templates[0].computeBounds();
    Packer packer(s);
    PackRequest r;
    r.node = uint32_t(node);
    r.count = 40;
    r.volume = shellVolume(glm::dvec3(10, 20, 30), 299.999, 300.001);
    r.orientation = Orientation::Radial;
    r.centre = glm::dvec3(10, 20, 30);
    r.containment = Containment::Centre;
    Rng rng(1);
    EXPECT_EQ(packer.pack({r}, rng)[0].placed, 40);
    for (const auto& inst : s.instances) {
        EXPECT_NEAR(glm::length(inst.position - glm::dvec3(10, 20, 30)), 300.0, 0.01);
        // Radial: the template's +z points away from the centre.
        const glm::dvec3 z = inst.rotation * glm::dvec3(0, 0, 1);
        EXPECT_GT(glm::dot(z, glm::normalize(inst.position - glm::dvec3(10, 20, 30))), 0.999);
    }
    // A round-cone shell: centres within [−20, 10] Å of the cone surface; far too many
    // copies for its area are refused, and the outcome says how many fit.
    const glm::dvec3 A(0, -300, 0), B(0, 350, 0);
    PackRequest c = r;
    c.count = 2000;
    c.attempts = 20;
    c.volume = roundConeShellVolume(A, 250, B, 100, -20, 10);
    c.containment = Containment::Centre;
    const size_t before = s.instances.size();
    const auto out = packer.pack({c}, rng);
    EXPECT_GT(out[0].placed, 100);
    EXPECT_LT(out[0].placed, 2000);
    for (size_t i = before; i < s.instances.size(); ++i) {
        const double d = roundConeDistance(s.instances[i].position, A, 250, B, 100);
        EXPECT_GE(d, -20.0 - 1e-9);
        EXPECT_LE(d, 10.0 + 1e-9);
    }
    EXPECT_LE(worstOverlap(worldAtoms(s)), 0.0);
    // The round-cone distance is exact at its poles and sides.
    EXPECT_NEAR(roundConeDistance({0, -600, 0}, A, 250, B, 100), 50.0, 1e-9);
    EXPECT_NEAR(roundConeDistance({0, 500, 0}, A, 250, B, 100), 50.0, 1e-9);
    EXPECT_NEAR(roundConeDistance({0, -300, 0}, A, 250, B, 100), -250.0, 1e-9);
    EXPECT_NEAR(shellVolume(glm::dvec3(0.0), 10, 20)->volume(), 4.0 / 3.0 * M_PI * (8000 - 1000), 1e-6);
}

// ---- builtin:hiv ----

TEST(SceneHiv, HierarchyAsInThePaper) {
    const Scene s = loadScene("builtin:hiv?scale=0.35&seed=2");
    EXPECT_NO_THROW(s.validate());
    std::map<std::string, int> count;
    for (const auto& inst : s.instances)
        count[s.path(int(inst.node))]++;
    for (const char* path :
         {"plasma", "virion", "virion/envelope", "virion/capsid", "virion/capsid/genome"}) {
        ASSERT_GE(s.findNode(path), 0) << path;
        EXPECT_GT(count[path], 0) << path;
    }
    EXPECT_EQ(s.nodes.size(), 5u);
    EXPECT_EQ(s.nodes[size_t(s.findNode("plasma"))].depth, 0);
    EXPECT_EQ(s.nodes[size_t(s.findNode("virion"))].depth, 0);
    EXPECT_EQ(s.nodes[size_t(s.findNode("virion/capsid/genome"))].depth, 2);
    EXPECT_EQ(s.maxDepth(), 2);
    // Compartments have distinct colours.
    std::set<PackedColor> colors;
    for (const auto& n : s.nodes)
        colors.insert(n.color);
    EXPECT_EQ(colors.size(), s.nodes.size());
}

TEST(SceneHiv, DefaultSizeAndDimensions) {
    const DefaultHiv& h = defaultHiv();
    const Scene& s = h.scene;
    std::printf("builtin:hiv: %.2f s, %zu instances, %llu atoms, %zu templates\n", h.seconds,
                s.instances.size(), static_cast<unsigned long long>(s.atomCount()), s.templates.size());
    EXPECT_GE(s.atomCount(), 1'000'000u);
    EXPECT_LE(s.atomCount(), 3'000'000u);
    const HivLayout& L = h.report.layout;
    const uint32_t envelope = uint32_t(s.findNode("virion/envelope")),
                   capsid = uint32_t(s.findNode("virion/capsid"));

    // Membrane: the lipids' atoms span a shell of outer diameter 1100-1200 Å, ~40 Å thick.
    double rMin = 1e9, rMax = 0.0;
    for (const auto& a : worldAtoms(s, [&](const Instance& i) {
             return i.node == envelope && s.templates[i.templateIndex].name.rfind("lipid", 0) == 0;
         })) {
        rMin = std::min(rMin, glm::length(a.p) - a.r);
        rMax = std::max(rMax, glm::length(a.p) + a.r);
    }
    EXPECT_GE(2.0 * rMax, 1100.0);
    EXPECT_LE(2.0 * rMax, 1200.0);
    EXPECT_NEAR(rMax - rMin, 40.0, 3.0);

    // Capsid: ~1000 Å long along its axis, ~500 and ~200 Å wide at its ends.
    const auto cap = worldAtoms(s, [&](const Instance& i) { return i.node == capsid; });
    ASSERT_FALSE(cap.empty());
    double uMin = 1e9, uMax = -1e9;
    for (const auto& a : cap) {
        const double u = glm::dot(a.p, L.capsidAxis);
        uMin = std::min(uMin, u - a.r), uMax = std::max(uMax, u + a.r);
    }
    EXPECT_NEAR(uMax - uMin, 1000.0, 100.0);
    double wide = 0.0, narrow = 0.0;
    for (const auto& a : cap) {
        const double u = glm::dot(a.p, L.capsidAxis);
        const double rho = glm::length(a.p - u * L.capsidAxis) + a.r;
        wide = std::max(wide, rho);
        if (u > uMax - 150.0) narrow = std::max(narrow, rho);
    }
    EXPECT_NEAR(2.0 * wide, 500.0, 50.0);
    EXPECT_NEAR(2.0 * narrow, 200.0, 60.0);
    // Capsomers: hexamers plus pentamers (the fivefold defects).
    std::map<std::string, int> kinds;
    for (const auto& inst : s.instances)
        kinds[s.templates[inst.templateIndex].name]++;
    EXPECT_GT(kinds["CA_hexamer"], 20);
    EXPECT_GT(kinds["CA_pentamer"], 2);
    EXPECT_EQ(kinds["RNA_strand_1"], 1);
    EXPECT_EQ(kinds["RNA_strand_2"], 1);
    int env = 0;
    for (const auto& c : h.report.counts)
        if (c.templateName == "Env_trimer") env = c.placed;
    EXPECT_GE(env, 10);
    EXPECT_LE(env, 14);

    // Centre: the virion centre in x and y (z shifts by the cut-away, documented).
    EXPECT_LT(std::abs(s.centre().x), 5.0);
    EXPECT_LT(std::abs(s.centre().y), 5.0);
    // Lipids with their neighbours, capsomers with theirs: never interpenetrating.
    EXPECT_LE(worstOverlap(worldAtoms(s, [&](const Instance& i) { return i.node == capsid; })), 0.0);
}

// cellPACK's own copy of the blood-plasma recipe (tests/data/recipes), the truth the built-in
// recipe is checked against.
RecipeContents upstreamPlasmaRecipe(const RecipeOptions& options = {}) {
    const auto path =
        std::filesystem::path(SEMSHADE_SOURCE_DIR) / "tests/data/recipes/BloodPlasma-no-HIV_fv2.1.json";
    std::ifstream in(path);
    return readFlatRecipe(nlohmann::json::parse(in), path.filename().string(), options);
}

TEST(SceneHiv, BuiltinPlasmaRecipeIsCellpacks) {
    // Same ingredients, order and counts as cellPACK's file; same stand-ins (colours included:
    // the recipe's where it has them, to the byte) whichever file they are read from.
    RecipeOptions options;
    options.atomVolume = 300.0;
    options.firstStandInSeed = 501;
    const RecipeContents upstream = upstreamPlasmaRecipe(options);
    const RecipeContents builtin = readFlatRecipe(builtinPlasmaRecipe(), "builtin", options);
    EXPECT_EQ(builtin.name, upstream.name);
    EXPECT_EQ(builtin.boundsVolume(), 300.0 * 1200.0 * 2200.0);
    EXPECT_EQ(builtin.boundsVolume(), upstream.boundsVolume());
    ASSERT_EQ(upstream.ingredients.size(), 18u);
    ASSERT_EQ(builtin.ingredients.size(), upstream.ingredients.size());
    for (size_t i = 0; i < upstream.ingredients.size(); ++i) {
        const RecipeIngredient &u = upstream.ingredients[i], &b = builtin.ingredients[i];
        EXPECT_EQ(b.object, u.object);
        EXPECT_EQ(b.count, u.count) << u.object;
        EXPECT_EQ(b.standIn.seed, 501u + i) << u.object;
        EXPECT_EQ(b.standIn.seed, u.standIn.seed) << u.object;
        EXPECT_EQ(b.standIn.massDa, u.standIn.massDa) << u.object;
        EXPECT_EQ(b.standIn.shape, u.standIn.shape) << u.object;
        EXPECT_EQ(b.standIn.subunits, u.standIn.subunits) << u.object;
        EXPECT_EQ(b.standIn.length, u.standIn.length) << u.object;
        EXPECT_EQ(b.standIn.density, u.standIn.density) << u.object;
        EXPECT_EQ(b.standIn.atomVolume, 300.0) << u.object;
        EXPECT_EQ(b.standIn.roughness, u.standIn.roughness) << u.object;
        EXPECT_EQ(b.standIn.color, u.standIn.color) << u.object;
    }
    // Where cellPACK gives a colour, the built-in recipe says so and rounds it to the same bytes.
    const auto path =
        std::filesystem::path(SEMSHADE_SOURCE_DIR) / "tests/data/recipes/BloodPlasma-no-HIV_fv2.1.json";
    std::ifstream in(path);
    const nlohmann::json upstreamJson = nlohmann::json::parse(in);
    for (const auto& ing : upstream.ingredients) {
        const auto& color = upstreamJson["objects"][ing.object]["color"];
        EXPECT_EQ(builtinPlasmaRecipe()["objects"][ing.object]["color_source"],
                  color.is_null() ? "semshade" : "recipe")
            << ing.object;
        if (color.is_null()) continue;
        const auto byte = [&](int k) { return int(std::lround(color[size_t(k)].get<double>() * 255.0)); };
        EXPECT_EQ(ing.standIn.color, packColor(uint8_t(byte(0)), uint8_t(byte(1)), uint8_t(byte(2))))
            << ing.object;
    }
}

TEST(SceneHiv, PlasmaFollowsTheRecipe) {
    const DefaultHiv& h = defaultHiv();
    const RecipeContents recipe = upstreamPlasmaRecipe();
    ASSERT_EQ(recipe.ingredients.size(), 18u);
    EXPECT_EQ(recipe.ingredients[9].object, "SerumAlbumin");
    EXPECT_EQ(recipe.ingredients[9].count, 805);
    int total = 0;
    for (const auto& i : recipe.ingredients)
        total += i.count;
    EXPECT_EQ(total, 1227);
    const double ratio = h.report.layout.plasmaVolume / recipe.boundsVolume();
    EXPECT_GT(ratio, 1.0);
    std::map<std::string, HivCount> byName;
    for (const auto& c : h.report.counts)
        if (c.node == "plasma") byName[c.templateName] = c;
    ASSERT_EQ(byName.size(), 18u);
    int placed = 0, requested = 0;
    for (const auto& ing : recipe.ingredients) {
        const HivCount& c = byName.at(ing.object);
        EXPECT_EQ(c.requested, int(std::lround(ing.count * ratio))) << ing.object;
        EXPECT_GE(c.placed, int(0.85 * c.requested)) << ing.object; // a crowded slab: a few may not fit
        EXPECT_EQ(c.kept, c.placed) << ing.object;                  // the cut-away spares the plasma
        placed += c.placed;
        requested += c.requested;
    }
    EXPECT_GE(placed, int(0.95 * requested));
    // The colours the recipe gives are kept.
    const Scene& s = h.scene;
    for (const auto& ing : recipe.ingredients) {
        for (const auto& t : s.templates) {
            if (t.name != ing.object) continue;
            for (int shift : {0, 8, 16}) { // atoms vary ±10% in brightness about the ingredient colour
                double mean = 0.0;
                for (const PackedColor c : t.colors)
                    mean += double((c >> shift) & 0xff);
                mean /= double(t.colors.size());
                const double expected = double((ing.standIn.color >> shift) & 0xff);
                EXPECT_NEAR(mean, expected, 0.12 * expected + 2.0) << ing.object;
            }
        }
    }
    // Plasma molecules stay out of the virion and inside the slab's sides.
    const uint32_t plasma = uint32_t(s.findNode("plasma"));
    for (const auto& inst : s.instances) {
        if (inst.node != plasma) continue;
        const auto& t = s.templates[inst.templateIndex];
        EXPECT_GT(glm::length(inst.position), h.report.layout.membraneMidRadius + 20.0);
        const glm::dvec3 c = inst.position + inst.rotation * glm::dvec3(t.boundsCentre);
        EXPECT_LE(std::max(std::abs(c.x), std::abs(c.y)) + t.boundsRadius,
                  0.5 * h.report.layout.plasmaWidth + 1e-6);
        EXPECT_LE(std::abs(inst.position.z), 0.5 * h.report.layout.plasmaThickness + 1e-6);
    }
}

TEST(SceneHiv, DeterministicForASeedAndAtomsApart) {
    const Scene a = loadScene("builtin:hiv?scale=0.3&seed=9");
    const Scene b = loadScene("builtin:hiv?scale=0.3&seed=9");
    std::string why;
    EXPECT_TRUE(sameScene(a, b, &why)) << why;
    EXPECT_FALSE(sameScene(a, loadScene("builtin:hiv?scale=0.3&seed=10"), nullptr));
    // Overlap between atoms of different molecules, whole scene: none beyond the packer's
    // tolerances (plasma and capsomer collision spheres may interpenetrate by 2-4.5 Å, and
    // reach ~3-5 Å past the atoms).
    EXPECT_LE(worstOverlap(worldAtoms(a)), 1.0);
    const Scene full = loadScene("builtin:hiv?scale=0.3&seed=9&cut=0");
    EXPECT_GT(full.instances.size(), a.instances.size());
    EXPECT_LT(glm::length(full.centre()), 10.0); // no cut-away: the virion centre
}

TEST(SceneHiv, ParametersAreValidated) {
    EXPECT_NE(errorOf([] { loadScene("builtin:hiv?scale=5"); }).find("scale='5' is outside"),
              std::string::npos);
    EXPECT_NE(errorOf([] { loadScene("builtin:hiv?cut=2"); }).find("cut"), std::string::npos);
    EXPECT_NE(
        errorOf([] { loadScene("builtin:hiv?frob=1"); }).find("known: scale, seed, cut, plasma_atom_volume"),
        std::string::npos);
    EXPECT_NE(errorOf([] { loadScene("builtin:nope"); }).find("builtin:hiv"), std::string::npos);
}

TEST(SceneHiv, RendersWithContentAcrossTheFrame) {
    const Scene s = loadScene("builtin:hiv?scale=0.35");
    Renderer r(test::device(), s);
    const int W = 192, H = 108;
    const Camera cam = makeCamera(s, CameraSpec{}, W, H);
    r.render(cam, FrameSize::of(W, H), {"id", "region"});
    const io::Image id = r.readAov("id");
    const io::Image fin = r.readAov("final");
    ASSERT_EQ(id.pixelCount(), size_t(W * H));
    // A 3 × 3 grid over the plasma slab's square: every cell mostly covered by molecules.
    int covered = 0;
    std::set<uint32_t> instances;
    for (int cy = 0; cy < 3; ++cy)
        for (int cx = 0; cx < 3; ++cx) {
            int hit = 0, n = 0;
            for (int y = H / 4 + cy * H / 6; y < H / 4 + (cy + 1) * H / 6; ++y)
                for (int x = W / 2 - H / 4 + cx * H / 6; x < W / 2 - H / 4 + (cx + 1) * H / 6; ++x) {
                    const uint32_t inst = id.uints[2 * size_t(y * W + x)];
                    ++n;
                    if (inst != 0xffffffffu) ++hit, instances.insert(inst);
                }
            EXPECT_GT(hit, n / 2) << "cell " << cx << "," << cy;
            covered += hit > n / 2;
        }
    EXPECT_EQ(covered, 9);
    EXPECT_GT(instances.size(), 100u);
    // The image is not flat: the centre (virion) differs from the plasma around it.
    const auto px = [&](int x, int y) {
        const float* p = &fin.floats[size_t(y * W + x) * size_t(fin.channelCount())];
        return glm::vec3(p[0], p[1], p[2]);
    };
    float spread = 0.0f;
    for (int y = 0; y < H; y += 4)
        for (int x = 0; x < W; x += 4)
            spread = std::max(spread, glm::length(px(x, y) - px(W / 2, H / 2)));
    EXPECT_GT(spread, 0.2f);
    // Background in the corners (the slab is square, the frame wide).
    EXPECT_EQ(id.uints[0], 0xffffffffu);
    // Regions at the coarsest level: plasma and virion both present.
    const io::Image region = r.readAov("region");
    std::set<uint32_t> regions(region.uints.begin(), region.uints.end());
    regions.erase(0u);
    EXPECT_GE(regions.size(), 2u);
}

// ---- scene files ----

TEST(SceneFile, RoundTripOfBuiltinHiv) {
    const Scene s = loadScene("builtin:hiv?scale=0.3");
    const std::string text = sceneToJson(s);
    const Scene back = parseSceneJson(text, "hiv.json");
    std::string why;
    EXPECT_TRUE(sameScene(s, back, &why)) << why;
    EXPECT_EQ(back.name, s.name);
    EXPECT_EQ(sceneToJson(back), text); // a fixed point
    // Through a file, atomically written, and through loadScene's .json dispatch.
    const auto dir =
        std::filesystem::temp_directory_path() / ("semshade-scene-test-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const auto path = dir / "hiv.json";
    writeSceneFile(path, s);
    EXPECT_TRUE(sameScene(s, loadScene(path.string()), &why)) << why;
    std::filesystem::remove_all(dir);
}

TEST(SceneFile, MinimalFileWithEveryTemplateSource) {
    const Scene s = loadScene((kScenes / "minimal.json").string());
    EXPECT_EQ(s.name, "minimal example");
    ASSERT_EQ(s.nodes.size(), 2u);
    EXPECT_EQ(s.findNode("cell/nucleus"), 1);
    EXPECT_EQ(s.nodes[1].color, packColor(230, 153, 51));
    ASSERT_EQ(s.templates.size(), 3u);
    ProceduralSpec spec;
    spec.massDa = 66500;
    spec.seed = 3;
    spec.subunits = 3;
    spec.color = packColor(0xdb, 0xc4, 0x94);
    EXPECT_EQ(s.templates[0].atoms, makeProceduralMolecule("albumin", spec).atoms);
    EXPECT_EQ(s.templates[1].colors[1], packColor(0, 255, 0, 0x80));
    EXPECT_EQ(s.templates[1].elements[1], "O");
    EXPECT_EQ(s.templates[2].elements[0], "P");
    ASSERT_EQ(s.instances.size(), 4u);
    EXPECT_NEAR(s.instances[1].rotation.z, 1.0, 1e-12); // [0,0,0,2] normalised
    EXPECT_EQ(s.instances[2].color, packColor(0x10, 0x20, 0x30));
    EXPECT_EQ(s.instances[3].color, 0u);
    EXPECT_EQ(s.instances[3].node, 1u);
}

TEST(SceneFile, BadFilesNameFileAndJsonPath) {
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"bad-unknown-template.json",
         "bad-unknown-template.json: /instances/1/template: unknown template 'foo'"},
        {"bad-unknown-compartment.json", "/instances/0/compartment: unknown compartment 'virion/nope'"},
        {"bad-zero-radius.json", "/templates/0/spheres/1/3: sphere radius must be > 0"},
        {"bad-overflow.json", "bad-overflow.json:3:76: not valid JSON (number overflow parsing '1e999'"},
        {"bad-nan.json", "bad-nan.json:2:46: not valid JSON (syntax error"},
        {"bad-version.json", "/version: unsupported version 2"},
        {"bad-truncated.json",
         "bad-truncated.json:3:1: not valid JSON (syntax error while parsing array - unexpected end"},
        {"bad-structure.json", "/templates/0/structure: structure file"}, // 1ubq.pdb next to it: no such file
        {"bad-mass.json", "/templates/0/procedural/mass_da: exceeds the limit of 1e8 Da"},
        {"bad-atom-count.json", "more than the limit of 5000000"},
        {"bad-key.json", "/compartments/0/colour: unknown key (known: name, color, children)"},
        {"bad-rotation.json", "/instances/0/rotation: the quaternion has zero length"},
        {"bad-duplicate-template.json", "/templates/1/name: duplicate template name 'bead'"},
        {"bad-color.json", "/compartments/0/color: colour '#12345' is not #rrggbb"},
        {"bad-shape.json", "/templates/0/procedural/shape: unknown shape 'cube'"},
        {"bad-binary.json", "bad-binary.json:1:1: not valid JSON"},
    };
    for (const auto& [file, expected] : cases) {
        const std::string what = errorOf([&] { loadScene((kScenes / file).string()); });
        EXPECT_NE(what.find(expected), std::string::npos) << file << ": " << what;
        EXPECT_NE(what.find(file), std::string::npos) << file << ": " << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << file << ": one line";
    }
    EXPECT_NE(errorOf([] { loadScene("/nonexistent/x.json"); }).find("no such file"), std::string::npos);
    EXPECT_NE(errorOf([] { parseSceneJson("[]", "a.json"); }).find("a.json: /: expected an object"),
              std::string::npos);
    EXPECT_NE(errorOf([] {
                  parseSceneJson(R"({"version":1,"compartments":[],"templates":[],"instances":[]})",
                                 "e.json");
              }).find("at least one compartment"),
              std::string::npos);
}

// ---- cellPACK recipes ----

TEST(SceneRecipe, SmallRecipePacksWithInheritanceAndKnownIngredients) {
    const auto dir = std::filesystem::path(SEMSHADE_SOURCE_DIR) / "tests/data/recipes";
    const Scene s = loadScene((dir / "small-recipe.json").string());
    EXPECT_EQ(s.name, "small test recipe");
    ASSERT_EQ(s.nodes.size(), 1u);
    EXPECT_EQ(s.nodes[0].name, "space");
    std::map<std::string, int> count;
    for (const auto& inst : s.instances)
        count[s.templates[inst.templateIndex].name]++;
    EXPECT_EQ(count["big"], 6);
    EXPECT_EQ(count["small"], 40);
    EXPECT_EQ(count["SerumAlbumin"], 10);
    for (const auto& t : s.templates) {
        if (t.name == "small") { // inherits base: radius 20, blue
            EXPECT_NEAR(t.boundsRadius, 20.0 * 1.3, 20.0 * 0.5);
            EXPECT_NEAR(double(t.colors[0] & 0xff), 0.2 * 255, 0.1 * 255);
        }
        if (t.name == "big") {
            EXPECT_NEAR(double(t.colors[0] & 0xff), 0.9 * 255, 0.1 * 255);
        }
    }
    for (const auto& inst : s.instances)
        EXPECT_LE(glm::length(glm::max(glm::abs(inst.position) - 200.0, glm::dvec3(0.0))), 1e-9);
    EXPECT_LE(worstOverlap(worldAtoms(s)), 2.0); // the plasma's packing tolerance
    // Deterministic.
    std::string why;
    EXPECT_TRUE(sameScene(s, loadScene((dir / "small-recipe.json").string()), &why)) << why;
}

TEST(SceneRecipe, BloodPlasmaRecipeLoadsAndPacks) {
    const auto path =
        std::filesystem::path(SEMSHADE_SOURCE_DIR) / "tests/data/recipes/BloodPlasma-no-HIV_fv2.1.json";
    std::ifstream in(path);
    const nlohmann::json root = nlohmann::json::parse(in);
    ASSERT_TRUE(isCellpackRecipe(root));
    std::vector<RecipeCount> counts;
    const Scene s = packCellpackRecipe(root, path.filename().string(), {}, &counts);
    EXPECT_EQ(s.name, "BloodPlasma-no-HIV");
    EXPECT_EQ(s.templates.size(), 18u);
    ASSERT_EQ(counts.size(), 18u);
    int requested = 0, placed = 0;
    for (const auto& c : counts) {
        requested += c.requested;
        placed += c.placed;
        EXPECT_GE(c.placed, int(0.85 * c.requested)) << c.object;
        if (c.object == "SerumAlbumin") {
            EXPECT_EQ(c.requested, 805);
        }
    }
    EXPECT_EQ(requested, 1227);
    EXPECT_GE(placed, int(0.95 * requested));
    // Heavy-atom stand-ins: millions of atoms from 18 templates.
    EXPECT_GT(s.atomCount(), 3'000'000u);
    EXPECT_LT(s.hostBytes(), 50'000'000u);
}

TEST(SceneRecipe, BadRecipesNameTheJsonPath) {
    const auto dir = std::filesystem::path(SEMSHADE_SOURCE_DIR) / "tests/data/recipes";
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"bad-unknown-object.json", "/composition/space/regions/interior/1/object: unknown object 'nope'"},
        {"bad-no-size.json", "/objects/mystery: no size for a stand-in: give 'radius'"},
        {"bad-compartment.json", "/composition/space/regions/interior/0: compartment 'cell'"},
        {"bad-count.json",
         "/composition/space/regions/interior/0/count: the recipe asks for more than the limit"},
    };
    for (const auto& [file, expected] : cases) {
        const std::string what = errorOf([&] { loadScene((dir / file).string()); });
        EXPECT_NE(what.find(expected), std::string::npos) << file << ": " << what;
        EXPECT_NE(what.find(file), std::string::npos) << file << ": " << what;
    }
    EXPECT_NE(errorOf([] {
                  parseSceneJson(R"({"format_version": "3.0", "objects": {}, "composition": {}})", "r.json");
              }).find("r.json: /format_version: unsupported cellPACK format '3.0'"),
              std::string::npos);
}

// An object's own "stand_in" sizes it as the built-in recipe's object of the same stand-in does;
// bad stand-ins and recipes with compartments (for readFlatRecipe) are refused with a JSON path.
TEST(SceneRecipe, StandInFieldsAndFlatRecipes) {
    const auto recipeWith = [](const std::string& object, const nlohmann::json& standIn) {
        nlohmann::json r = {
            {"format_version", "2.1"},
            {"bounding_box", {{-200, -200, -200}, {200, 200, 200}}},
            {"objects", {{object, {{"color", {0.86, 0.77, 0.58}}}}}},
            {"composition",
             {{"space", {{"regions", {{"interior", {{{"object", object}, {"count", 3}}}}}}}}}}};
        if (!standIn.is_null()) r["objects"][object]["stand_in"] = standIn;
        return r;
    };
    const nlohmann::json albumin = {
        {"mass_da", 66500}, {"shape", "globular"}, {"subunits", 3}, {"density", 1.35}};
    const RecipeContents own = readFlatRecipe(recipeWith("albumin_copy", albumin), "own.json");
    const RecipeContents known = readFlatRecipe(recipeWith("SerumAlbumin", nullptr), "known.json");
    ASSERT_EQ(own.ingredients.size(), 1u);
    ASSERT_EQ(known.ingredients.size(), 1u);
    const ProceduralSpec &a = own.ingredients[0].standIn, &b = known.ingredients[0].standIn;
    EXPECT_EQ(a.massDa, 66500.0);
    EXPECT_EQ(a.subunits, 3);
    EXPECT_EQ(a.shape, MoleculeShape::Globular);
    EXPECT_EQ(a.massDa, b.massDa);
    EXPECT_EQ(a.density, b.density);
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.color, b.color);
    EXPECT_EQ(makeProceduralMolecule("x", a).atoms.size(), makeProceduralMolecule("x", b).atoms.size());
    EXPECT_EQ(own.boundsVolume(), 400.0 * 400.0 * 400.0);

    nlohmann::json badShape = albumin;
    badShape["shape"] = "cube";
    EXPECT_NE(errorOf([&] {
                  readFlatRecipe(recipeWith("p", badShape), "bad.json");
              }).find("bad.json: /objects/p/stand_in/shape:"),
              std::string::npos);
    EXPECT_NE(errorOf([&] {
                  readFlatRecipe(recipeWith("p", nlohmann::json{{"shape", "sphere"}}), "bad.json");
              }).find("bad.json: /objects/p/stand_in: a stand-in needs 'mass_da'"),
              std::string::npos);
    const auto nested = std::filesystem::path(SEMSHADE_SOURCE_DIR) / "tests/data/recipes/nested-recipe.json";
    std::ifstream in(nested);
    EXPECT_NE(errorOf([&] {
                  readFlatRecipe(nlohmann::json::parse(in), "nested-recipe.json");
              }).find("nested-recipe.json: /composition: expected a recipe without compartments"),
              std::string::npos);
}

// tests/data/recipes/nested-recipe.json: a cell (sphere, 420 Å) in a box, holding a nucleus and
// three vesicles, with interior and surface ingredients at every level.
TEST(SceneRecipe, NestedCompartmentsAndSurfaceRegions) {
    const auto path = std::filesystem::path(SEMSHADE_SOURCE_DIR) / "tests/data/recipes/nested-recipe.json";
    std::ifstream in(path);
    const nlohmann::json root = nlohmann::json::parse(in);
    std::vector<RecipeCount> counts;
    std::vector<RecipeCompartment> comps;
    const Scene s = packCellpackRecipe(root, "nested-recipe.json", {}, &counts, &comps);

    // Hierarchy: compartments as child nodes, surfaces as "surface" children.
    for (const char* p : {"space", "space/cell", "space/cell/surface", "space/cell/nucleus",
                          "space/cell/nucleus/surface", "space/cell/vesicle 1", "space/cell/vesicle 2",
                          "space/cell/vesicle 3", "space/cell/vesicle 3/surface"})
        EXPECT_GE(s.findNode(p), 0) << p;
    EXPECT_EQ(s.nodes.size(), 11u); // space, cell (+surface), nucleus (+surface), 3 vesicles (+3 surfaces)
    EXPECT_EQ(s.maxDepth(), 3);
    EXPECT_EQ(s.nodes[size_t(s.findNode("space/cell/nucleus"))].parent, s.findNode("space/cell"));

    // Counts per compartment as the recipe asks; this sparse recipe has room for every copy.
    std::map<std::string, int> requested, placedByNode, placed;
    for (const auto& c : counts) {
        requested[c.compartment + ":" + c.object] += c.requested;
        placed[c.compartment + ":" + c.object] += c.placed;
    }
    EXPECT_EQ(requested["space:plasma_protein"], 40);
    EXPECT_EQ(requested["space/cell:cytosol_protein"], 45);
    EXPECT_EQ(requested["space/cell/surface:receptor"], 50);
    EXPECT_EQ(requested["space/cell/nucleus:chromatin"], 12);
    EXPECT_EQ(requested["space/cell/nucleus/surface:pore"], 16);
    for (int v = 1; v <= 3; ++v) {
        EXPECT_EQ(requested["space/cell/vesicle " + std::to_string(v) + ":protein"], 2);
        EXPECT_EQ(requested["space/cell/vesicle " + std::to_string(v) + "/surface:coat"], 10);
    }
    for (const auto& [k, n] : requested)
        EXPECT_EQ(placed[k], n) << k;
    for (const Instance& inst : s.instances)
        placedByNode[s.path(int(inst.node))]++;
    for (const auto& [k, n] : placed)
        EXPECT_EQ(placedByNode[k.substr(0, k.find(':'))] > 0, n > 0) << k;

    // Geometry: every compartment inside its parent, clear of its siblings.
    std::map<std::string, RecipeCompartment> byPath;
    for (const auto& c : comps)
        byPath[c.path] = c;
    ASSERT_EQ(comps.size(), 6u);
    const auto& cell = byPath.at("space/cell");
    EXPECT_DOUBLE_EQ(cell.radius, 420.0);
    for (const auto& c : comps) {
        if (c.path == "space" || c.path == "space/cell") continue;
        EXPECT_LE(glm::length(c.centre - cell.centre) + c.radius, cell.radius + 1e-9) << c.path;
        for (const auto& o : comps) {
            if (o.path == c.path || o.path == "space" || o.path == "space/cell") continue;
            EXPECT_GE(glm::length(c.centre - o.centre), c.radius + o.radius - 1e-9)
                << c.path << " vs " << o.path;
        }
    }
    for (int a = 0; a < 3; ++a) {
        EXPECT_GE(cell.centre[a] - cell.radius, -700.0);
        EXPECT_LE(cell.centre[a] + cell.radius, 700.0);
    }

    // Surface ingredients sit on their membrane; interior ones lie wholly inside their compartment
    // and outside the compartments within it; the box's own molecules stay out of the cell.
    for (const Instance& inst : s.instances) {
        const std::string node = s.path(int(inst.node));
        const MoleculeTemplate& t = s.templates[inst.templateIndex];
        const auto slash = node.rfind("/surface");
        if (slash != std::string::npos && slash + 8 == node.size()) {
            const auto& c = byPath.at(node.substr(0, slash));
            EXPECT_NEAR(glm::length(inst.position - c.centre), c.radius, kRecipeSurfaceTolerance + 1e-9)
                << node;
            continue;
        }
        const glm::dmat3 m = glm::mat3_cast(inst.rotation);
        if (node == "space") {
            for (const auto& a : t.atoms)
                EXPECT_GE(glm::length(inst.position + m * glm::dvec3(a) - cell.centre),
                          cell.radius + a.w - 1e-6);
            continue;
        }
        const auto& c = byPath.at(node);
        // Atoms (not the bounding sphere) inside the compartment.
        for (const auto& a : t.atoms) {
            const glm::dvec3 w = inst.position + m * glm::dvec3(a);
            EXPECT_LE(glm::length(w - c.centre) + a.w, c.radius + 1e-6) << node;
            if (node != "space/cell") continue;
            for (const auto& o : comps) {
                if (o.path.rfind("space/cell/", 0) != 0) continue;
                EXPECT_GE(glm::length(w - o.centre), o.radius + a.w - 1e-6) << o.path;
            }
        }
    }
    EXPECT_LE(worstOverlap(worldAtoms(s)), 2.0); // the packer's tolerance

    // Deterministic for a seed, different for another.
    std::string why;
    EXPECT_TRUE(sameScene(s, packCellpackRecipe(root, "nested-recipe.json"), &why)) << why;
    RecipeOptions other;
    other.seed = 2;
    EXPECT_FALSE(sameScene(s, packCellpackRecipe(root, "nested-recipe.json", other), nullptr));
}

TEST(SceneRecipe, BadCompartmentsNameTheJsonPath) {
    const auto dir = std::filesystem::path(SEMSHADE_SOURCE_DIR) / "tests/data/recipes";
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"bad-surface-root.json", "/composition/space/regions/surface: the bounding box has no surface"},
        {"bad-unknown-entry.json",
         "/composition/space/regions/interior/0: unknown composition entry 'nowhere'"},
        {"bad-too-big.json", "/composition/space/regions/interior/0: compartment 'cell' (radius 80"},
        {"bad-cycle.json", "/composition/b/regions/interior/0: compartment 'a' is listed twice"},
    };
    for (const auto& [file, expected] : cases) {
        const std::string what = errorOf([&] { loadScene((dir / file).string()); });
        EXPECT_NE(what.find(expected), std::string::npos) << file << ": " << what;
        EXPECT_NE(what.find(file), std::string::npos) << file << ": " << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
}
