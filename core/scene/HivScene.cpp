// builtin:hiv: the HIV-1 virion in blood plasma, packed procedurally (HivScene.hpp).
#include "scene/HivScene.hpp"

#include "io/Progress.hpp"
#include "scene/Packer.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <stdexcept>
#include <tuple>

namespace semshade {
namespace {

constexpr double kPi = 3.141592653589793;

PackedColor rgb(double r, double g, double b) {
    const auto c = [](double v) { return uint8_t(std::clamp(std::lround(v * 255.0), 0l, 255l)); };
    return packColor(c(r), c(g), c(b));
}

// Compartment colours: the paper's Fig. 1 regions (plasma blue, virion orange, capsid white).
const PackedColor kPlasmaNode = packColor(80, 130, 220), kVirionNode = packColor(240, 150, 50),
                  kEnvelopeNode = packColor(120, 200, 90), kCapsidNode = packColor(235, 235, 225),
                  kGenomeNode = packColor(250, 205, 60);

struct Builder {
    Scene& scene;
    std::map<std::pair<uint32_t, uint32_t>, size_t> countIndex;
    std::deque<HivCount> counts; // references stay valid as kinds are added

    uint32_t add(MoleculeTemplate t) {
        t.computeBounds();
        scene.templates.push_back(std::move(t));
        return uint32_t(scene.templates.size() - 1);
    }
    HivCount& count(uint32_t t, uint32_t node) {
        const auto key = std::make_pair(t, node);
        auto it = countIndex.find(key);
        if (it == countIndex.end()) {
            it = countIndex.emplace(key, counts.size()).first;
            HivCount c;
            c.templateName = scene.templates[t].name;
            c.node = scene.path(int(node));
            counts.push_back(c);
        }
        return counts[it->second];
    }
    void record(const std::vector<PackOutcome>& outs) {
        for (const auto& o : outs) {
            auto& c = count(o.templateIndex, o.node);
            c.requested += o.requested;
            c.placed += o.placed;
        }
    }
};

ProceduralSpec virionSpec(double massDa, uint32_t seed, PackedColor color) {
    ProceduralSpec s;
    s.massDa = massDa;
    s.seed = seed;
    s.color = color;
    return s;
}

Lobe lobe(glm::dvec3 centre, glm::dvec3 semi, glm::dquat rot = glm::dquat(1, 0, 0, 0)) {
    Lobe l;
    l.centre = centre;
    l.semiAxes = semi;
    l.rotation = rot;
    return l;
}

// One CA monomer as NTD + CTD lobes, placed at angle `phi` of an n-fold ring (the ring's
// axis is +z, the capsid's outside): NTDs ring the centre on top, CTDs sit lower and wider.
void caLobes(std::vector<Lobe>& out, double phi, double ringScale) {
    const glm::dquat spin = glm::angleAxis(phi, glm::dvec3(0, 0, 1));
    const glm::dvec3 radial(std::cos(phi), std::sin(phi), 0.0);
    const glm::dvec3 offset = glm::dvec3(std::cos(phi + 0.45), std::sin(phi + 0.45), 0.0);
    out.push_back(lobe(radial * (19.5 * ringScale) + glm::dvec3(0, 0, 8.0), {12.0, 13.0, 24.0}, spin));
    out.push_back(lobe(offset * (25.0 * ringScale) + glm::dvec3(0, 0, -14.0), {12.0, 13.0, 17.0}, spin));
}

MoleculeTemplate caCapsomer(const std::string& name, int fold, PackedColor color, uint32_t seed) {
    std::vector<Lobe> lobes;
    const double ringScale = fold == 6 ? 1.0 : std::sin(kPi / 6.0) / std::sin(kPi / fold);
    for (int k = 0; k < fold; ++k) caLobes(lobes, 2.0 * kPi * k / fold, ringScale);
    return makeLobedMolecule(name, lobes, virionSpec(25600.0 * fold, seed, color));
}

void checkParams(const HivParams& p) {
    if (!(p.scale >= 0.2 && p.scale <= 2.0))
        throw std::invalid_argument("builtin:hiv: scale " + std::to_string(p.scale) + " is outside [0.2, 2]");
    if (!(p.plasmaAtomVolume >= 10.0 && p.plasmaAtomVolume <= 5000.0))
        throw std::invalid_argument("builtin:hiv: plasma_atom_volume is outside [10, 5000] Å^3");
}

} // namespace

const std::vector<PlasmaIngredient>& bloodPlasmaRecipe() {
    using S = MoleculeShape;
    // Counts and colours: BloodPlasma-no-HIV_fv2.1.json. Masses: the named PDB entries' or the
    // proteins' usual molecular masses (ingredients named by mass use that mass). LDL particles
    // are lipid-rich (density ~1.03), which gives their ~200 Å diameter.
    static const std::vector<PlasmaIngredient> recipe = {
        {"Heparin", 2, rgb(0.4157, 0.7569, 0.8980), true, 15000, S::Chain, 6, 90, 1.35, "3irl"},
        {"IgG_Antibody_1mer", 109, rgb(0.58, 0.66, 0.84), false, 150000, S::YShaped, 1, 0, 1.35, "igg.pdb"},
        {"dLDL", 2, rgb(0.5608, 0.3961, 0.6784), true, 2.3e6, S::Sphere, 0, 0, 1.05, "EMD-5239"},
        {"AntiTrypsin", 70, rgb(0.5608, 0.3961, 0.6784), true, 52000, S::Globular, 1, 0, 1.35, "1atu"},
        {"Ceruloplasmin", 3, rgb(0.7686, 0.7137, 0.6078), true, 132000, S::Globular, 3, 0, 1.35, "1kcw"},
        {"Hemoglobin", 1, rgb(0.7569, 0.1843, 0.1451), true, 64500, S::Globular, 2, 0, 1.35, "2hhb"},
        {"i2tsc_63kD", 40, rgb(0.5804, 0.5961, 0.6039), true, 63000, S::Globular, 2, 0, 1.35, "2tsc"},
        {"Fibrinogen", 15, rgb(0.8510, 0.6157, 0.2039), true, 340000, S::Trinodular, 0, 450, 1.35, "3ghg"},
        {"i1ysx_23kD", 10, rgb(0.70, 0.58, 0.48), false, 23000, S::Globular, 1, 0, 1.35, "1ysx"},
        {"SerumAlbumin", 805, rgb(0.86, 0.77, 0.58), false, 66500, S::Globular, 3, 0, 1.35, "1e7i"},
        {"iLDL", 2, rgb(0.62, 0.48, 0.74), false, 3.0e6, S::Sphere, 0, 0, 1.02, "EMD-5241"},
        {"iIgA_Antibody_2mer", 10, rgb(0.50, 0.72, 0.80), false, 335000, S::YShaped, 2, 0, 1.35, "igg_dim.pdb"},
        {"Insulin", 2, rgb(0.9686, 0.7490, 0.2314), true, 5800, S::Globular, 1, 0, 1.35, "2hui"},
        {"FactorH1", 4, rgb(0.6353, 0.5961, 0.4039), true, 155000, S::Chain, 20, 380, 1.35, "3gau"},
        {"i7aat_91kD", 40, rgb(0.72, 0.64, 0.52), false, 91000, S::Globular, 2, 0, 1.35, "7aat"},
        {"iIgM_Antibody_5mer", 2, rgb(0.45, 0.58, 0.80), false, 970000, S::YShaped, 5, 0, 1.35, "2rcj"},
        {"Transferrin", 40, rgb(0.1725, 0.7569, 0.0078), true, 80000, S::Globular, 2, 0, 1.35, "1lfg"},
        {"i1smd_56kD", 70, rgb(0.7529, 0.7647, 0.7451), true, 56000, S::Globular, 1, 0, 1.35, "1smd"},
    };
    return recipe;
}

Scene makeHivScene(const HivParams& params, HivReport* report, ProgressSink* progress) {
    checkParams(params);
    ProgressStep building = startStep(progress, "building builtin:hiv");
    const double S = params.scale;
    Scene scene;
    scene.name = "builtin:hiv";
    const uint32_t plasma = uint32_t(scene.addNode("plasma", -1, kPlasmaNode));
    const uint32_t virion = uint32_t(scene.addNode("virion", -1, kVirionNode));
    const uint32_t envelope = uint32_t(scene.addNode("envelope", int(virion), kEnvelopeNode));
    const uint32_t capsid = uint32_t(scene.addNode("capsid", int(virion), kCapsidNode));
    const uint32_t genome = uint32_t(scene.addNode("genome", int(capsid), kGenomeNode));

    Builder b{scene, {}, {}};
    Rng root(params.seed);
    Packer packer(scene, 24.0);
    // Each packing of a part as a step of its own: the plasma alone is most of the time.
    const auto pack = [&](const char* part, const std::vector<PackRequest>& requests, Rng& rng) {
        ProgressStep step = startStep(progress, std::string("packing ") + part, 0, "molecules");
        b.record(packer.pack(requests, rng, &step));
    };
    const glm::dvec3 O(0.0);

    HivLayout L;
    L.membraneMidRadius = 560.0 * S;
    L.membraneThickness = 40.0;
    const double rMid = L.membraneMidRadius, rOuter = rMid + 20.0, rInner = rMid - 20.0;

    // ---- envelope: Env spikes, then the bilayer around them (the matrix follows the capsid) ----
    {
        std::vector<Lobe> env;
        for (int k = 0; k < 3; ++k) {
            const double phi = 2.0 * kPi * k / 3.0;
            const glm::dvec3 r(std::cos(phi), std::sin(phi), 0.0);
            const glm::dquat spin = glm::angleAxis(phi, glm::dvec3(0, 0, 1));
            env.push_back(lobe(r * 30.0 + glm::dvec3(0, 0, 88.0), {30.0, 24.0, 27.0}, spin)); // gp120
            env.push_back(lobe(r * 11.0 + glm::dvec3(0, 0, 45.0), {10.0, 10.0, 24.0}, spin)); // gp41 ectodomain
            env.push_back(lobe(r * 8.0 + glm::dvec3(0, 0, 0.0), {4.5, 4.5, 21.0}, spin));     // TM helix
        }
        const uint32_t tEnv = b.add(makeLobedMolecule("Env_trimer", env, virionSpec(250000, 101, rgb(0.18, 0.58, 0.64))));
        // Two spikes at the poles of z make the uncut virion's bounds, and so the scene's centre,
        // symmetric about the virion centre; the rest are random.
        const int nEnv = std::max(2, int(std::lround(12.0 * S * S)));
        auto& ce = b.count(tEnv, envelope);
        for (const double zs : {1.0, -1.0}) {
            ce.requested++;
            ce.placed += packer.tryPlace(tEnv, envelope, {0.0, 0.0, zs * rMid}, alignZ({0.0, 0.0, zs}, 0.3)) >= 0;
        }
        PackRequest r;
        r.templateIndex = tEnv;
        r.node = envelope;
        r.count = nEnv - 2;
        r.volume = shellVolume(O, rMid - 1e-3, rMid + 1e-3);
        r.orientation = Orientation::Radial;
        r.containment = Containment::Centre;
        Rng g = root.fork(1);
        pack("Env spikes", {r}, g);
    }
    {
        const uint32_t tOuter = b.add(makeLipid("lipid_outer", rgb(0.64, 0.86, 0.46), rgb(0.46, 0.68, 0.33)));
        const uint32_t tInner = b.add(makeLipid("lipid_inner", rgb(0.56, 0.80, 0.50), rgb(0.40, 0.62, 0.36)));
        Rng g = root.fork(2);
        const double areaPerLipid = 65.0;
        for (const bool outer : {true, false}) {
            const uint32_t t = outer ? tOuter : tInner;
            const double rHead = outer ? rMid + 16.3 : rMid - 16.3;
            const int n = int(std::lround(4.0 * kPi * rHead * rHead / areaPerLipid));
            auto& c = b.count(t, envelope);
            c.requested += n;
            // Fibonacci sphere: near-uniform, near-hexagonal spacing, no packing needed.
            const double golden = kPi * (3.0 - std::sqrt(5.0));
            const double twist = g.uniform(0.0, 2.0 * kPi);
            for (int i = 0; i < n; ++i) {
                const double z = 1.0 - (2.0 * i + 1.0) / n;
                const double rr = std::sqrt(std::max(0.0, 1.0 - z * z));
                const double phi = golden * i + twist;
                const glm::dvec3 dir(rr * std::cos(phi), rr * std::sin(phi), z);
                const glm::dquat q = alignZ(outer ? dir : -dir, g.uniform(0.0, 2.0 * kPi));
                if (packer.tryPlace(t, envelope, O + dir * rMid, q) >= 0) c.placed++;
            }
        }
    }
    // ---- capsid: a fullerene-like cone of capsomers on a round cone's mid-surface ----
    const uint32_t tHex = b.add(caCapsomer("CA_hexamer", 6, rgb(0.95, 0.94, 0.90), 201));
    const uint32_t tPent = b.add(caCapsomer("CA_pentamer", 5, rgb(0.97, 0.80, 0.64), 202));
    double capTop = 0.0, capBottom = 0.0; // the capsomers' extent along their axis (outside +z)
    for (const auto& a : scene.templates[tHex].atoms) {
        capTop = std::max(capTop, double(a.z + a.w));
        capBottom = std::min(capBottom, double(a.z - a.w));
    }
    L.capsidLength = 1000.0 * S;
    L.capsidNarrowRadius = std::max(100.0 * S, capTop + 30.0);
    L.capsidWideRadius = std::max(250.0 * S, L.capsidNarrowRadius + 20.0);
    L.capsidAxis = glm::dvec3(0.0, 1.0, 0.0); // in the cut plane x = 0: the opening shows it end to end
    L.capsidWideCentre = O + L.capsidAxis * (-0.5 * L.capsidLength + L.capsidWideRadius);
    L.capsidNarrowCentre = O + L.capsidAxis * (0.5 * L.capsidLength - L.capsidNarrowRadius);
    L.capsidWideDiameter = 2.0 * L.capsidWideRadius;
    L.capsidNarrowDiameter = 2.0 * L.capsidNarrowRadius;
    const glm::dvec3 A = L.capsidWideCentre, B = L.capsidNarrowCentre;
    const double ra = L.capsidWideRadius, rb = L.capsidNarrowRadius;
    {
        // The lateral surface of a cone is developable: a flat hexagonal lattice rolled onto it
        // keeps its spacing exactly (one seam where the sector closes). The two spherical caps
        // are filled greedily from their poles on dense Fibonacci candidates; the first 7
        // capsomers at the wide pole are pentamers (fullerene cones of mature HIV-1 have 7 at the
        // wide end and 5 at the narrow end; see below for the narrow end).
        const double Ra = ra - capTop, Rb = rb - capTop, D = glm::length(B - A); // outer surface at ra, rb
        const double sinB = (Ra - Rb) / D, cosB = std::sqrt(1.0 - sinB * sinB);
        const double spacing = 100.0; // hexamer centre-to-centre (HIV-1 CA lattice: 93–100 Å)
        const glm::dvec3 ax = L.capsidAxis;
        const glm::dvec3 e1 = glm::normalize(glm::cross(ax, glm::dvec3(0, 0, 1)));
        const glm::dvec3 e2 = glm::cross(ax, e1);
        Rng g = root.fork(4);
        auto& ch = b.count(tHex, capsid);
        auto& cp = b.count(tPent, capsid);
        const auto place = [&](bool pent, const glm::dvec3& p, const glm::dvec3& n, double spin, double tolerance = 3.0) {
            auto& c = pent ? cp : ch;
            c.requested++;
            // Collision spheres reach ~4.5 Å past the atoms: a 3 Å tolerance lets neighbouring
            // capsomers close up as in the real lattice while their atoms stay apart.
            const bool ok = packer.tryPlace(pent ? tPent : tHex, capsid, p, alignZ(n, spin), 0, tolerance) >= 0;
            c.placed += ok;
            return ok;
        };
        // Lateral lattice: apex distance s, sector angle psi ∈ [0, 2π sinβ) ↔ cone angle psi / sinβ.
        const double sA = Ra * cosB / sinB, sB = Rb * cosB / sinB, sector = 2.0 * kPi * sinB;
        const double apexU = D + Rb * sinB + sB * cosB; // axial coordinate of the apex (from A)
        const double rot = g.uniform(0.0, kPi / 3.0);
        const glm::dvec2 a1 = spacing * glm::dvec2(std::cos(rot), std::sin(rot));
        const glm::dvec2 a2 = spacing * glm::dvec2(std::cos(rot + kPi / 3.0), std::sin(rot + kPi / 3.0));
        const int span = int(std::ceil(sA / spacing)) + 2;
        for (int i = -2 * span; i <= 2 * span; ++i)
            for (int j = -2 * span; j <= 2 * span; ++j) {
                const glm::dvec2 q = double(i) * a1 + double(j) * a2;
                const double sq = glm::length(q);
                double psi = std::atan2(q.y, q.x);
                if (psi < 0.0) psi += 2.0 * kPi;
                if (sq < sB || sq > sA || psi >= sector) continue;
                const double phi = psi / sinB;
                const double u = apexU - sq * cosB, rho = sq * sinB;
                const glm::dvec3 radial = e1 * std::cos(phi) + e2 * std::sin(phi);
                place(false, A + ax * u + radial * rho, glm::normalize(ax * sinB + radial * cosB), phi + rot);
            }
        // Caps: candidates on each sphere beyond its tangent circle, pole first.
        for (const bool wide : {true, false}) {
            const double R = wide ? Ra : Rb;
            const glm::dvec3 C = wide ? A : B, pole = wide ? -ax : ax;
            const double capCos = wide ? -sinB : sinB; // cap: dot(dir, pole) > capCos
            const int n = std::max(64, int(4.0 * kPi * R * R / (spacing * spacing / 16.0)));
            std::vector<std::pair<double, glm::dvec3>> cand;
            const double golden = kPi * (3.0 - std::sqrt(5.0));
            for (int i = 0; i < n; ++i) {
                const double z = 1.0 - (2.0 * i + 1.0) / n, rr = std::sqrt(std::max(0.0, 1.0 - z * z));
                const glm::dvec3 local(rr * std::cos(golden * i), rr * std::sin(golden * i), z);
                const glm::dvec3 dir = glm::normalize(pole * local.z + e1 * local.x + e2 * local.y);
                if (glm::dot(dir, pole) > capCos - 0.05) cand.emplace_back(-glm::dot(dir, pole), dir);
            }
            cand.emplace_back(-1.0, pole);
            std::sort(cand.begin(), cand.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
            // The narrow end is too tight for five separate pentamers at this size: its pole gets
            // one, allowed to close up a little more (4.5 Å, still clear of the atoms).
            int pentamers = wide ? 7 : 1;
            for (const auto& [key, dir] : cand) {
                const bool pent = pentamers > 0;
                const bool ok = place(pent, C + dir * R, dir, g.uniform(0.0, 2.0 * kPi), wide ? 3.0 : 4.5);
                if (ok && pent) --pentamers;
                if (!ok) (pent ? cp : ch).requested--; // a candidate that does not fit is no missing capsomer
            }
        }
    }

    // ---- matrix: MA trimers under the inner leaflet, around the capsid's ends ----
    {
        std::vector<Lobe> ma;
        for (int k = 0; k < 3; ++k) {
            const double phi = 2.0 * kPi * k / 3.0;
            const glm::dvec3 r(std::cos(phi), std::sin(phi), 0.0);
            ma.push_back(lobe(r * 17.0, {17.0, 15.0, 14.0}, glm::angleAxis(phi, glm::dvec3(0, 0, 1))));
        }
        const uint32_t tMA = b.add(makeLobedMolecule("MA_trimer", ma, virionSpec(3 * 15000.0, 102, rgb(0.38, 0.54, 0.90))));
        const double rMA = rInner - 24.0;
        PackRequest r;
        r.templateIndex = tMA;
        r.node = envelope;
        // A partial lattice (mature virions keep only patches of the matrix shell ordered).
        r.count = int(std::lround(0.22 * 4.0 * kPi * rMA * rMA / (kPi * 38.0 * 38.0)));
        r.volume = shellVolume(O, rMA - 1e-3, rMA + 1e-3);
        r.orientation = Orientation::Radial;
        r.containment = Containment::Centre;
        r.attempts = 40;
        Rng g = root.fork(3);
        pack("matrix", {r}, g);
    }

    // ---- genome: NC, RT and IN first, then two RNA strands as bead chains threading them ----
    const double wall = capTop - capBottom + 4.0;
    const VolumePtr interior = roundConeVolume(A, std::max(ra - wall, 22.0), B, std::max(rb - wall, 12.0));
    {
        const double bead = 3.4, step = 6.0;
        const int nt = std::max(200, int(std::lround(9200.0 * S * S * S)));
        std::vector<PackRequest> reqs;
        const auto protein = [&](const char* name, double mass, int subunits, uint32_t seed, PackedColor color, double n) {
            auto spec = virionSpec(mass, seed, color);
            spec.subunits = subunits;
            PackRequest r;
            r.templateIndex = b.add(makeProceduralMolecule(name, spec));
            r.node = genome;
            r.count = std::max(1, int(std::lround(n)));
            r.volume = interior;
            reqs.push_back(r);
        };
        protein("NC", 7000, 1, 301, rgb(0.88, 0.46, 0.40), 2.0 * nt / 60.0); // one NC per ~60 nt
        protein("RT", 117000, 2, 302, rgb(0.74, 0.46, 0.86), 10.0 * S * S * S);
        protein("IN", 32000, 1, 303, rgb(0.96, 0.56, 0.20), 20.0 * S * S * S);
        Rng gp = root.fork(21);
        pack("genome proteins", reqs, gp);

        // Self-avoiding walks (bead spacing 6 Å as in single-stranded RNA) inside the capsid,
        // around everything placed so far; beads only touch their chain neighbours.
        std::vector<glm::dvec3> placedBeads;
        std::map<std::tuple<int, int, int>, std::vector<uint32_t>> grid;
        const double cell = 8.0;
        const auto cellOf = [&](const glm::dvec3& p) {
            return std::make_tuple(int(std::floor(p.x / cell)), int(std::floor(p.y / cell)), int(std::floor(p.z / cell)));
        };
        const auto clashes = [&](const glm::dvec3& p, size_t ignoreFrom) {
            const auto [cx, cy, cz] = cellOf(p);
            for (int x = cx - 1; x <= cx + 1; ++x)
                for (int y = cy - 1; y <= cy + 1; ++y)
                    for (int z = cz - 1; z <= cz + 1; ++z) {
                        const auto it = grid.find({x, y, z});
                        if (it == grid.end()) continue;
                        for (const uint32_t j : it->second)
                            if (j < ignoreFrom && glm::length(p - placedBeads[j]) < 2.0 * bead) return true;
                    }
            return false;
        };
        const auto free = [&](const glm::dvec3& q, size_t ignoreFrom) {
            return interior->distance(q) <= -bead && packer.sphereFits(q, bead) && !clashes(q, ignoreFrom);
        };
        for (int strand = 0; strand < 2; ++strand) {
            Rng g = root.fork(10 + strand);
            std::vector<glm::dvec3> beads;
            glm::dvec3 p = interior->sample(g);
            for (int tries = 0; tries < 10000 && !free(p, placedBeads.size()); ++tries) p = interior->sample(g);
            glm::dvec3 d = g.unitVector();
            for (int i = 0; i < nt; ++i) {
                beads.push_back(p);
                placedBeads.push_back(p);
                grid[cellOf(p)].push_back(uint32_t(placedBeads.size() - 1));
                const size_t ignore = placedBeads.size() >= 2 ? placedBeads.size() - 2 : 0;
                for (int attempt = 0; attempt < 60; ++attempt) {
                    glm::dvec3 nd = glm::normalize(d + 0.9 * g.unitVector());
                    if (attempt > 20) nd = glm::normalize(-interior->normal(p) + 1.2 * g.unitVector());
                    const glm::dvec3 q = p + nd * step;
                    if (!free(q, ignore)) continue;
                    d = nd;
                    p = q;
                    break;
                }
                // A walk boxed in keeps its place: the next bead coincides (within the strand only).
            }
            glm::dvec3 mean(0.0);
            for (const auto& q : beads) mean += q;
            mean /= double(beads.size());
            MoleculeTemplate t;
            t.name = "RNA_strand_" + std::to_string(strand + 1);
            const PackedColor rna = strand == 0 ? rgb(1.0, 0.84, 0.22) : rgb(1.0, 0.74, 0.18);
            for (size_t i = 0; i < beads.size(); ++i) {
                t.atoms.emplace_back(glm::vec3(beads[i] - mean), float(bead));
                t.colors.push_back(i % 3 == 0 ? shadeColor(rna, 0.92) : rna);
                t.elements.emplace_back("P");
            }
            const uint32_t ti = b.add(std::move(t));
            packer.setProxy(ti, scene.templates[ti].atoms);
            auto& c = b.count(ti, genome);
            c.requested++;
            // Tolerance: bead positions were checked in double, the template stores floats.
            if (packer.tryPlace(ti, genome, mean, glm::dquat(1, 0, 0, 0), 0, 0.01) >= 0) c.placed++;
        }
    }

    // ---- virion lumen: proteins between the matrix layer and the capsid ----
    {
        const VolumePtr lumen = subtractVolume(sphereVolume(O, rInner - 34.0), roundConeVolume(A, ra + 3.0, B, rb + 3.0));
        struct Kind {
            const char* name;
            double mass;
            int count, subunits;
            PackedColor color;
        };
        const Kind kinds[] = {{"CypA", 18000, 60, 1, rgb(0.90, 0.62, 0.72)},
                              {"Vpr", 11000, 40, 1, rgb(0.62, 0.82, 0.92)},
                              {"PR_dimer", 22000, 20, 2, rgb(0.86, 0.86, 0.50)}};
        std::vector<PackRequest> reqs;
        uint32_t seed = 401;
        for (const auto& k : kinds) {
            auto spec = virionSpec(k.mass, seed++, k.color);
            spec.subunits = k.subunits;
            PackRequest r;
            r.templateIndex = b.add(makeProceduralMolecule(k.name, spec));
            r.node = virion;
            r.count = std::max(1, int(std::lround(k.count * S * S * S)));
            r.volume = lumen;
            reqs.push_back(r);
        }
        Rng g = root.fork(5);
        pack("virion lumen", reqs, g);
    }

    // ---- plasma: the cellPACK recipe at its own concentration, in a slab around the virion ----
    {
        L.plasmaWidth = 2400.0 * S;
        L.plasmaThickness = 300.0;
        const double half = 0.5 * L.plasmaWidth, T = L.plasmaThickness;
        const double exclusion = rOuter + 2.0;
        const double zc = std::min(0.5 * T, exclusion);
        L.plasmaVolume = L.plasmaWidth * L.plasmaWidth * T - kPi * (2.0 * exclusion * exclusion * zc - 2.0 * zc * zc * zc / 3.0);
        // Molecule centres fill the slab (the volume the counts refer to, as in cellPACK);
        // molecules stay inside its sides but may reach past its faces.
        const VolumePtr slab = subtractVolume(boxVolume({-half, -half, -0.5 * T}, {half, half, 0.5 * T}),
                                              sphereVolume(O, exclusion));
        const VolumePtr sides = boxVolume({-half, -half, -0.5 * T - 400.0}, {half, half, 0.5 * T + 400.0});
        std::vector<PackRequest> reqs;
        uint32_t seed = 501;
        for (const auto& ing : bloodPlasmaRecipe()) {
            ProceduralSpec spec;
            spec.massDa = ing.massDa;
            spec.seed = seed++;
            spec.shape = ing.shape;
            spec.subunits = ing.subunits;
            spec.length = ing.length;
            spec.density = ing.density;
            spec.atomVolume = params.plasmaAtomVolume;
            spec.roughness = 2.5 * std::max(1.0, std::cbrt(params.plasmaAtomVolume / kHeavyAtomVolume));
            spec.color = ing.color;
            PackRequest r;
            r.templateIndex = b.add(makeProceduralMolecule(ing.name, spec));
            r.node = plasma;
            r.count = int(std::lround(ing.recipeCount * L.plasmaVolume / kRecipeVolume));
            r.volume = slab;
            r.containment = Containment::Centre;
            r.within = sides;
            r.attempts = 200;
            r.tolerance = 2.0;
            reqs.push_back(r);
        }
        Rng g = root.fork(6);
        pack("plasma", reqs, g);
    }

    // ---- cut-away: leave out the front half (z > 0) of the virion but not the genome, as
    // cut-away illustrations of HIV do: a camera on +z sees the capsid, the genome in it, the
    // membrane's section and the matrix lining its back half. ----
    if (params.cutaway) {
        std::vector<Instance> kept;
        kept.reserve(scene.instances.size());
        for (const auto& inst : scene.instances) {
            const bool cuttable = inst.node == virion || inst.node == envelope || inst.node == capsid;
            if (cuttable && inst.position.z > 0.0) continue;
            kept.push_back(inst);
        }
        scene.instances.swap(kept);
    }
    for (auto& c : b.counts) c.kept = 0;
    for (const auto& inst : scene.instances) b.count(inst.templateIndex, inst.node).kept++;

    scene.finalize();
    building.done(formatCount(scene.instances.size()) + " molecules, " + formatCount(scene.atomCount()) +
                  " atoms");
    if (report) {
        report->layout = L;
        report->counts.assign(b.counts.begin(), b.counts.end());
    }
    return scene;
}

} // namespace semshade
