// builtin:hiv: the HIV-1 virion in blood plasma (HivScene.hpp). The virion's parts are built here
// and in HivCapsid.cpp from tables of their molecules; the plasma is the built-in cellPACK recipe
// (core/scene/recipes/blood-plasma.json) read by the recipe loader and packed into a slab.
#include "scene/HivScene.hpp"

#include "io/Progress.hpp"
#include "scene/CellpackRecipe.hpp"
#include "scene/HivBuild.hpp"
#include "scene/RecipeStandIns.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace semshade {
namespace hiv {

PackedColor rgb(double r, double g, double b) {
    const auto c = [](double v) { return uint8_t(std::clamp(std::lround(v * 255.0), 0l, 255l)); };
    return packColor(c(r), c(g), c(b));
}

Build::Build(const HivParams& p, Scene& s, ProgressSink* sink)
    : params(p), scene(s), progress(sink), packer(s, 24.0), root(p.seed) {}

uint32_t Build::add(MoleculeTemplate t) {
    t.computeBounds();
    scene.templates.push_back(std::move(t));
    return uint32_t(scene.templates.size() - 1);
}

HivCount& Build::count(uint32_t t, uint32_t node) {
    const auto key = std::make_pair(t, node);
    auto it = countIndex_.find(key);
    if (it == countIndex_.end()) {
        it = countIndex_.emplace(key, counts.size()).first;
        HivCount c;
        c.templateName = scene.templates[t].name;
        c.node = scene.path(int(node));
        counts.push_back(c);
    }
    return counts[it->second];
}

void Build::pack(const char* part, const std::vector<PackRequest>& requests, Rng& rng) {
    // Each packing of a part as a step of its own: the plasma alone is most of the time.
    ProgressStep step = startStep(progress, std::string("packing ") + part, 0, "molecules");
    for (const PackOutcome& o : packer.pack(requests, rng, &step)) {
        HivCount& c = count(o.templateIndex, o.node);
        c.requested += o.requested;
        c.placed += o.placed;
    }
}

std::vector<PackRequest> proteinRequests(Build& b, const std::vector<ProteinKind>& kinds, uint32_t node,
                                         const VolumePtr& volume, int nucleotides) {
    const double S = b.params.scale;
    std::vector<PackRequest> requests;
    for (const ProteinKind& k : kinds) {
        ProceduralSpec spec;
        spec.massDa = k.massDa;
        spec.seed = k.seed;
        spec.color = k.color;
        spec.subunits = k.subunits;
        PackRequest r;
        r.templateIndex = b.add(makeProceduralMolecule(k.name, spec));
        r.node = node;
        const double copies =
            k.perNucleotides > 0.0 ? k.copies * nucleotides / k.perNucleotides : k.copies * S * S * S;
        r.count = std::max(1, int(std::lround(copies)));
        r.volume = volume;
        requests.push_back(r);
    }
    return requests;
}

namespace {

// Compartment colours: the paper's Fig. 1 regions (plasma blue, virion orange, capsid white).
const PackedColor kPlasmaNode = packColor(80, 130, 220), kVirionNode = packColor(240, 150, 50),
                  kEnvelopeNode = packColor(120, 200, 90), kCapsidNode = packColor(235, 235, 225),
                  kGenomeNode = packColor(250, 205, 60);

/// A lobe of each protomer of an n-fold ring protein, in the protomer's frame: `radius` Å out
/// from the ring axis (+z) and `z` Å along it.
struct ProtomerLobe {
    double radius, z;
    glm::dvec3 semiAxes;
};

/// A ring protein made of ellipsoidal lobes (Env and MA trimers).
struct RingProtein {
    const char* name;
    int fold;
    std::vector<ProtomerLobe> lobes;
    double massDa;
    uint32_t seed;
    PackedColor color;
};

MoleculeTemplate makeRingProtein(const RingProtein& p) {
    std::vector<Lobe> lobes;
    for (int k = 0; k < p.fold; ++k) {
        const double phi = 2.0 * kPi * k / p.fold;
        const glm::dvec3 r(std::cos(phi), std::sin(phi), 0.0);
        const glm::dquat spin = glm::angleAxis(phi, glm::dvec3(0, 0, 1));
        for (const ProtomerLobe& l : p.lobes) {
            Lobe lobe;
            lobe.centre = r * l.radius + glm::dvec3(0, 0, l.z);
            lobe.semiAxes = l.semiAxes;
            lobe.rotation = spin;
            lobes.push_back(lobe);
        }
    }
    ProceduralSpec spec;
    spec.massDa = p.massDa;
    spec.seed = p.seed;
    spec.color = p.color;
    return makeLobedMolecule(p.name, lobes, spec);
}

// Env: per protomer gp120, the gp41 ectodomain and the transmembrane helix.
const RingProtein kEnvTrimer = {
    "Env_trimer",
    3,
    {{30.0, 88.0, {30.0, 24.0, 27.0}}, {11.0, 45.0, {10.0, 10.0, 24.0}}, {8.0, 0.0, {4.5, 4.5, 21.0}}},
    250000,
    101,
    rgb(0.18, 0.58, 0.64)};
const RingProtein kMatrixTrimer = {"MA_trimer", 3,   {{17.0, 0.0, {17.0, 15.0, 14.0}}},
                                   3 * 15000.0, 102, rgb(0.38, 0.54, 0.90)};
// Virion lumen, between the matrix layer and the capsid.
const std::vector<ProteinKind> kLumenProteins = {{"CypA", 18000, 1, 401, rgb(0.90, 0.62, 0.72), 60},
                                                 {"Vpr", 11000, 1, 402, rgb(0.62, 0.82, 0.92), 40},
                                                 {"PR_dimer", 22000, 2, 403, rgb(0.86, 0.86, 0.50), 20}};

/// A radially oriented layer of `count` copies with centres on the sphere of radius r.
PackRequest sphereLayer(uint32_t templateIndex, uint32_t node, int count, double r) {
    PackRequest req;
    req.templateIndex = templateIndex;
    req.node = node;
    req.count = count;
    req.volume = shellVolume(glm::dvec3(0.0), r - 1e-3, r + 1e-3);
    req.orientation = Orientation::Radial;
    req.containment = Containment::Centre;
    return req;
}

void buildEnvSpikes(Build& b) {
    const uint32_t env = b.add(makeRingProtein(kEnvTrimer));
    const double S = b.params.scale, rMid = b.layout.membraneMidRadius;
    // Two spikes at the poles of z make the uncut virion's bounds, and so the scene's centre,
    // symmetric about the virion centre; the rest are random.
    const int spikes = std::max(2, int(std::lround(12.0 * S * S)));
    HivCount& c = b.count(env, b.envelope);
    for (const double zs : {1.0, -1.0}) {
        c.requested++;
        c.placed +=
            b.packer.tryPlace(env, b.envelope, {0.0, 0.0, zs * rMid}, alignZ({0.0, 0.0, zs}, 0.3)) >= 0;
    }
    Rng g = b.root.fork(1);
    b.pack("Env spikes", {sphereLayer(env, b.envelope, spikes - 2, rMid)}, g);
}

// Two leaflets of lipids on Fibonacci spheres: near-uniform, near-hexagonal spacing, no packing needed.
void buildBilayer(Build& b) {
    const uint32_t outerLipid = b.add(makeLipid("lipid_outer", rgb(0.64, 0.86, 0.46), rgb(0.46, 0.68, 0.33)));
    const uint32_t innerLipid = b.add(makeLipid("lipid_inner", rgb(0.56, 0.80, 0.50), rgb(0.40, 0.62, 0.36)));
    Rng g = b.root.fork(2);
    const double rMid = b.layout.membraneMidRadius, areaPerLipid = 65.0;
    for (const bool outer : {true, false}) {
        const uint32_t t = outer ? outerLipid : innerLipid;
        const double rHead = outer ? rMid + 16.3 : rMid - 16.3;
        const int n = int(std::lround(4.0 * kPi * rHead * rHead / areaPerLipid));
        HivCount& c = b.count(t, b.envelope);
        c.requested += n;
        const double golden = kPi * (3.0 - std::sqrt(5.0));
        const double twist = g.uniform(0.0, 2.0 * kPi);
        for (int i = 0; i < n; ++i) {
            const double z = 1.0 - (2.0 * i + 1.0) / n;
            const double rr = std::sqrt(std::max(0.0, 1.0 - z * z));
            const double phi = golden * i + twist;
            const glm::dvec3 dir(rr * std::cos(phi), rr * std::sin(phi), z);
            const glm::dquat q = alignZ(outer ? dir : -dir, g.uniform(0.0, 2.0 * kPi));
            if (b.packer.tryPlace(t, b.envelope, glm::dvec3(0.0) + dir * rMid, q) >= 0) c.placed++;
        }
    }
}

// MA trimers under the inner leaflet, around the capsid's ends.
void buildMatrix(Build& b) {
    const uint32_t ma = b.add(makeRingProtein(kMatrixTrimer));
    const double rMA = b.layout.membraneMidRadius - 20.0 - 24.0;
    // A partial lattice (mature virions keep only patches of the matrix shell ordered).
    PackRequest r = sphereLayer(ma, b.envelope,
                                int(std::lround(0.22 * 4.0 * kPi * rMA * rMA / (kPi * 38.0 * 38.0))), rMA);
    r.attempts = 40;
    Rng g = b.root.fork(3);
    b.pack("matrix", {r}, g);
}

void buildLumen(Build& b) {
    const HivLayout& L = b.layout;
    const VolumePtr lumen = subtractVolume(sphereVolume(glm::dvec3(0.0), L.membraneMidRadius - 20.0 - 34.0),
                                           roundConeVolume(L.capsidWideCentre, L.capsidWideRadius + 3.0,
                                                           L.capsidNarrowCentre, L.capsidNarrowRadius + 3.0));
    const std::vector<PackRequest> requests = proteinRequests(b, kLumenProteins, b.virion, lumen);
    Rng g = b.root.fork(5);
    b.pack("virion lumen", requests, g);
}

// The plasma: the built-in recipe's ingredients at the recipe's concentration, in a slab
// around the virion (seeds 501, 502, ... in recipe order).
void buildPlasma(Build& b) {
    HivLayout& L = b.layout;
    RecipeOptions options;
    options.atomVolume = b.params.plasmaAtomVolume;
    options.firstStandInSeed = 501;
    const RecipeContents recipe = readFlatRecipe(builtinPlasmaRecipe(), "builtin plasma recipe", options);
    L.plasmaWidth = 2400.0 * b.params.scale;
    L.plasmaThickness = 300.0;
    const double half = 0.5 * L.plasmaWidth, T = L.plasmaThickness;
    const double exclusion = L.membraneMidRadius + 20.0 + 2.0;
    const double zc = std::min(0.5 * T, exclusion);
    L.plasmaVolume = L.plasmaWidth * L.plasmaWidth * T -
                     kPi * (2.0 * exclusion * exclusion * zc - 2.0 * zc * zc * zc / 3.0);
    // Molecule centres fill the slab (the volume the counts refer to, as in cellPACK);
    // molecules stay inside its sides but may reach past its faces.
    const VolumePtr slab = subtractVolume(boxVolume({-half, -half, -0.5 * T}, {half, half, 0.5 * T}),
                                          sphereVolume(glm::dvec3(0.0), exclusion));
    const VolumePtr sides = boxVolume({-half, -half, -0.5 * T - 400.0}, {half, half, 0.5 * T + 400.0});
    std::vector<PackRequest> requests;
    for (const RecipeIngredient& ing : recipe.ingredients) {
        PackRequest r;
        r.templateIndex = b.add(makeProceduralMolecule(ing.object, ing.standIn));
        r.node = b.plasma;
        r.count = int(std::lround(ing.count * L.plasmaVolume / recipe.boundsVolume()));
        r.volume = slab;
        r.containment = Containment::Centre;
        r.within = sides;
        r.attempts = 200;
        r.tolerance = 2.0;
        requests.push_back(r);
    }
    Rng g = b.root.fork(6);
    b.pack("plasma", requests, g);
}

// Cut-away: leave out the front half (z > 0) of the virion but not the genome, as cut-away
// illustrations of HIV do: a camera on +z sees the capsid, the genome in it, the membrane's
// section and the matrix lining its back half.
void cutAway(Build& b) {
    std::vector<Instance> kept;
    kept.reserve(b.scene.instances.size());
    for (const auto& inst : b.scene.instances) {
        const bool cuttable = inst.node == b.virion || inst.node == b.envelope || inst.node == b.capsid;
        if (cuttable && inst.position.z > 0.0) continue;
        kept.push_back(inst);
    }
    b.scene.instances.swap(kept);
}

/// The parts in building order, which is also the order of their forks of the root stream and
/// of their templates: changing it changes the scene.
constexpr void (*kHivParts[])(Build&) = {buildEnvSpikes, buildBilayer, buildCapsid, buildMatrix,
                                         buildGenome,    buildLumen,   buildPlasma};

void checkParams(const HivParams& p) {
    if (!(p.scale >= 0.2 && p.scale <= 2.0))
        throw std::invalid_argument("builtin:hiv: scale " + std::to_string(p.scale) + " is outside [0.2, 2]");
    if (!(p.plasmaAtomVolume >= 10.0 && p.plasmaAtomVolume <= 5000.0))
        throw std::invalid_argument("builtin:hiv: plasma_atom_volume is outside [10, 5000] Å^3");
}

} // namespace
} // namespace hiv

Scene makeHivScene(const HivParams& params, HivReport* report, ProgressSink* progress) {
    hiv::checkParams(params);
    ProgressStep building = startStep(progress, "building builtin:hiv");
    Scene scene;
    scene.name = "builtin:hiv";
    hiv::Build b(params, scene, progress);
    b.plasma = uint32_t(scene.addNode("plasma", -1, hiv::kPlasmaNode));
    b.virion = uint32_t(scene.addNode("virion", -1, hiv::kVirionNode));
    b.envelope = uint32_t(scene.addNode("envelope", int(b.virion), hiv::kEnvelopeNode));
    b.capsid = uint32_t(scene.addNode("capsid", int(b.virion), hiv::kCapsidNode));
    b.genome = uint32_t(scene.addNode("genome", int(b.capsid), hiv::kGenomeNode));
    b.layout.membraneMidRadius = 560.0 * params.scale;
    b.layout.membraneThickness = 40.0;
    for (const auto part : hiv::kHivParts)
        part(b);
    if (params.cutaway) hiv::cutAway(b);
    for (auto& c : b.counts)
        c.kept = 0;
    for (const auto& inst : scene.instances)
        b.count(inst.templateIndex, inst.node).kept++;

    scene.finalize();
    building.done(formatCount(scene.instances.size()) + " molecules, " + formatCount(scene.atomCount()) +
                  " atoms");
    if (report) {
        report->layout = b.layout;
        report->counts.assign(b.counts.begin(), b.counts.end());
    }
    return scene;
}

} // namespace semshade
