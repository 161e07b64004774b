// builtin:hiv's capsid (a fullerene-like cone of CA capsomers) and the genome inside it (HivBuild.hpp).
#include "scene/HivBuild.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

namespace semshade::hiv {
namespace {

Lobe lobe(glm::dvec3 centre, glm::dvec3 semi, glm::dquat rot) {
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

struct Capsomer {
    const char* name;
    int fold;
    PackedColor color;
    uint32_t seed;
};

MoleculeTemplate caCapsomer(const Capsomer& c) {
    std::vector<Lobe> lobes;
    const double ringScale = c.fold == 6 ? 1.0 : std::sin(kPi / 6.0) / std::sin(kPi / c.fold);
    for (int k = 0; k < c.fold; ++k)
        caLobes(lobes, 2.0 * kPi * k / c.fold, ringScale);
    ProceduralSpec spec;
    spec.massDa = 25600.0 * c.fold;
    spec.seed = c.seed;
    spec.color = c.color;
    return makeLobedMolecule(c.name, lobes, spec);
}

/// The capsid's surface frame and the capsomers placed on it.
struct CapsidLattice {
    Build& b;
    uint32_t hexamer, pentamer;
    glm::dvec3 A, B, ax, e1, e2; ///< wide and narrow centres, axis, two normals to it
    double Ra, Rb, sinB, cosB;   ///< capsomer-centre radii at the ends, the cone's half-angle
    Rng rng;
    static constexpr double spacing = 100.0; // hexamer centre-to-centre (HIV-1 CA lattice: 93–100 Å)

    bool place(bool pent, const glm::dvec3& p, const glm::dvec3& n, double spin, double tolerance = 3.0) {
        HivCount& c = b.count(pent ? pentamer : hexamer, b.capsid);
        c.requested++;
        // Collision spheres reach ~4.5 Å past the atoms: a 3 Å tolerance lets neighbouring
        // capsomers close up as in the real lattice while their atoms stay apart.
        const bool ok =
            b.packer.tryPlace(pent ? pentamer : hexamer, b.capsid, p, alignZ(n, spin), 0, tolerance) >= 0;
        c.placed += ok;
        return ok;
    }

    // The lateral surface of a cone is developable: a flat hexagonal lattice rolled onto it keeps
    // its spacing exactly (one seam where the sector closes). Apex distance s, sector angle
    // psi ∈ [0, 2π sinβ) ↔ cone angle psi / sinβ.
    void lateral() {
        const double D = glm::length(B - A);
        const double sA = Ra * cosB / sinB, sB = Rb * cosB / sinB, sector = 2.0 * kPi * sinB;
        const double apexU = D + Rb * sinB + sB * cosB; // axial coordinate of the apex (from A)
        const double rot = rng.uniform(0.0, kPi / 3.0);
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
    }

    // A spherical cap, filled greedily from its pole on dense Fibonacci candidates beyond its
    // tangent circle. The first capsomers are pentamers: fullerene cones of mature HIV-1 have 7 at
    // the wide end and 5 at the narrow end, but the narrow end is too tight for five separate
    // pentamers at this size: its pole gets one, allowed to close up a little more (4.5 Å, still
    // clear of the atoms).
    void cap(bool wide) {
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
        int pentamers = wide ? 7 : 1;
        for (const auto& [key, dir] : cand) {
            const bool pent = pentamers > 0;
            const bool ok = place(pent, C + dir * R, dir, rng.uniform(0.0, 2.0 * kPi), wide ? 3.0 : 4.5);
            if (ok && pent) --pentamers;
            // A candidate that does not fit is no missing capsomer.
            if (!ok) b.count(pent ? pentamer : hexamer, b.capsid).requested--;
        }
    }
};

// The capsid's dimensions (HivScene.hpp) from the scale and the capsomers' height.
void capsidLayout(Build& b) {
    HivLayout& L = b.layout;
    const double S = b.params.scale;
    L.capsidLength = 1000.0 * S;
    L.capsidNarrowRadius = std::max(100.0 * S, b.capTop + 30.0);
    L.capsidWideRadius = std::max(250.0 * S, L.capsidNarrowRadius + 20.0);
    L.capsidAxis = glm::dvec3(0.0, 1.0, 0.0); // in the cut plane x = 0: the opening shows it end to end
    L.capsidWideCentre = glm::dvec3(0.0) + L.capsidAxis * (-0.5 * L.capsidLength + L.capsidWideRadius);
    L.capsidNarrowCentre = glm::dvec3(0.0) + L.capsidAxis * (0.5 * L.capsidLength - L.capsidNarrowRadius);
    L.capsidWideDiameter = 2.0 * L.capsidWideRadius;
    L.capsidNarrowDiameter = 2.0 * L.capsidNarrowRadius;
}

/// Bead chains that avoid themselves and everything packed: a hash grid of the beads so far.
class BeadWalls {
  public:
    BeadWalls(Build& b, VolumePtr interior, double bead)
        : b_(b), interior_(std::move(interior)), bead_(bead) {}

    /// Whether a bead fits at `q`, ignoring beads from index `ignoreFrom` on (its chain neighbours).
    bool free(const glm::dvec3& q, size_t ignoreFrom) const {
        return interior_->distance(q) <= -bead_ && b_.packer.sphereFits(q, bead_) && !clashes(q, ignoreFrom);
    }
    void add(const glm::dvec3& p) {
        beads_.push_back(p);
        grid_[cellOf(p)].push_back(uint32_t(beads_.size() - 1));
    }
    size_t size() const { return beads_.size(); }

  private:
    static constexpr double kCell = 8.0;
    std::tuple<int, int, int> cellOf(const glm::dvec3& p) const {
        return {int(std::floor(p.x / kCell)), int(std::floor(p.y / kCell)), int(std::floor(p.z / kCell))};
    }
    bool clashes(const glm::dvec3& p, size_t ignoreFrom) const {
        const auto [cx, cy, cz] = cellOf(p);
        for (int x = cx - 1; x <= cx + 1; ++x)
            for (int y = cy - 1; y <= cy + 1; ++y)
                for (int z = cz - 1; z <= cz + 1; ++z) {
                    const auto it = grid_.find({x, y, z});
                    if (it == grid_.end()) continue;
                    for (const uint32_t j : it->second)
                        if (j < ignoreFrom && glm::length(p - beads_[j]) < 2.0 * bead_) return true;
                }
        return false;
    }

    Build& b_;
    VolumePtr interior_;
    double bead_;
    std::vector<glm::dvec3> beads_;
    std::map<std::tuple<int, int, int>, std::vector<uint32_t>> grid_;
};

// One RNA strand: a self-avoiding walk (bead spacing 6 Å as in single-stranded RNA) inside the
// capsid, around everything placed so far; placed as one molecule whose proxy is its beads.
void threadRnaStrand(Build& b, BeadWalls& walls, const Volume& interior, int strand, int nucleotides, Rng g) {
    const double bead = 3.4, step = 6.0;
    std::vector<glm::dvec3> beads;
    glm::dvec3 p = interior.sample(g);
    for (int tries = 0; tries < 10000 && !walls.free(p, walls.size()); ++tries)
        p = interior.sample(g);
    glm::dvec3 d = g.unitVector();
    for (int i = 0; i < nucleotides; ++i) {
        beads.push_back(p);
        walls.add(p);
        const size_t ignore = walls.size() >= 2 ? walls.size() - 2 : 0;
        for (int attempt = 0; attempt < 60; ++attempt) {
            glm::dvec3 nd = glm::normalize(d + 0.9 * g.unitVector());
            if (attempt > 20) nd = glm::normalize(-interior.normal(p) + 1.2 * g.unitVector());
            const glm::dvec3 q = p + nd * step;
            if (!walls.free(q, ignore)) continue;
            d = nd;
            p = q;
            break;
        }
        // A walk boxed in keeps its place: the next bead coincides (within the strand only).
    }
    glm::dvec3 mean(0.0);
    for (const auto& q : beads)
        mean += q;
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
    b.packer.setProxy(ti, b.scene.templates[ti].atoms);
    HivCount& c = b.count(ti, b.genome);
    c.requested++;
    // Tolerance: bead positions were checked in double, the template stores floats.
    if (b.packer.tryPlace(ti, b.genome, mean, glm::dquat(1, 0, 0, 0), 0, 0.01) >= 0) c.placed++;
}

} // namespace

void buildCapsid(Build& b) {
    const uint32_t hexamer = b.add(caCapsomer({"CA_hexamer", 6, rgb(0.95, 0.94, 0.90), 201}));
    const uint32_t pentamer = b.add(caCapsomer({"CA_pentamer", 5, rgb(0.97, 0.80, 0.64), 202}));
    for (const auto& a : b.scene.templates[hexamer].atoms) {
        b.capTop = std::max(b.capTop, double(a.z + a.w));
        b.capBottom = std::min(b.capBottom, double(a.z - a.w));
    }
    capsidLayout(b);
    const HivLayout& L = b.layout;
    CapsidLattice lattice{
        b, hexamer, pentamer, L.capsidWideCentre, L.capsidNarrowCentre, L.capsidAxis, {}, {}, 0,
        0, 0,       0,        b.root.fork(4)};
    // Capsomer centres sit capTop inside the outer surface.
    lattice.Ra = L.capsidWideRadius - b.capTop;
    lattice.Rb = L.capsidNarrowRadius - b.capTop;
    lattice.sinB = (lattice.Ra - lattice.Rb) / glm::length(lattice.B - lattice.A);
    lattice.cosB = std::sqrt(1.0 - lattice.sinB * lattice.sinB);
    lattice.e1 = glm::normalize(glm::cross(lattice.ax, glm::dvec3(0, 0, 1)));
    lattice.e2 = glm::cross(lattice.ax, lattice.e1);
    b.count(hexamer, b.capsid); // the hexamers' count first, as the lattice reports them
    b.count(pentamer, b.capsid);
    lattice.lateral();
    for (const bool wide : {true, false})
        lattice.cap(wide);
}

void buildGenome(Build& b) {
    const HivLayout& L = b.layout;
    const double S = b.params.scale;
    const double wall = b.capTop - b.capBottom + 4.0;
    const VolumePtr interior =
        roundConeVolume(L.capsidWideCentre, std::max(L.capsidWideRadius - wall, 22.0), L.capsidNarrowCentre,
                        std::max(L.capsidNarrowRadius - wall, 12.0));
    const int nt = std::max(200, int(std::lround(9200.0 * S * S * S)));
    // One NC per ~60 nt of either strand; a few RT and IN.
    const std::vector<ProteinKind> proteins = {{"NC", 7000, 1, 301, rgb(0.88, 0.46, 0.40), 2.0, 60.0},
                                               {"RT", 117000, 2, 302, rgb(0.74, 0.46, 0.86), 10.0},
                                               {"IN", 32000, 1, 303, rgb(0.96, 0.56, 0.20), 20.0}};
    const std::vector<PackRequest> requests = proteinRequests(b, proteins, b.genome, interior, nt);
    Rng g = b.root.fork(21);
    b.pack("genome proteins", requests, g);
    BeadWalls walls(b, interior, 3.4);
    for (int strand = 0; strand < 2; ++strand)
        threadRnaStrand(b, walls, *interior, strand, nt, b.root.fork(10 + strand));
}

} // namespace semshade::hiv
