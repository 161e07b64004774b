// Procedural molecule stand-ins sized from molecular mass (ProceduralMolecule.hpp).
#include "scene/ProceduralMolecule.hpp"

#include "scene/Packer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace semshade {
namespace {

constexpr double kPi = 3.141592653589793;

uint64_t mix(uint64_t x) {
    x ^= x >> 33;
    x *= 0xff51afd7ed558ccdull;
    x ^= x >> 33;
    x *= 0xc4ceb9fe1a85ec53ull;
    return x ^ (x >> 33);
}

double hashUnit(uint64_t seed, int64_t i, int64_t j, int64_t k, uint64_t salt) {
    uint64_t h = mix(seed ^ 0x5851F42D4C957F2Dull);
    h = mix(h ^ uint64_t(i) * 0x9E3779B97F4A7C15ull);
    h = mix(h ^ uint64_t(j) * 0xC2B2AE3D27D4EB4Full);
    h = mix(h ^ uint64_t(k) * 0x165667B19E3779F9ull);
    h = mix(h ^ salt);
    return double(h >> 11) * 0x1.0p-53;
}

// Smooth bumps: a few plane waves of one wavelength in random directions, |n| ≲ 1.
struct Bumps {
    glm::dvec3 k[6];
    double phase[6];
    Bumps(uint64_t seed, double wavelength) {
        Rng rng(seed ^ 0xB0B5ull);
        for (int i = 0; i < 6; ++i) {
            k[i] = rng.unitVector() * (2.0 * kPi / wavelength);
            phase[i] = rng.uniform(0.0, 2.0 * kPi);
        }
    }
    double operator()(const glm::dvec3& p) const {
        double s = 0.0;
        for (int i = 0; i < 6; ++i)
            s += std::sin(glm::dot(k[i], p) + phase[i]);
        return s / 2.45; // ≈ unit standard deviation × ~1.4
    }
};

glm::dquat xTo(const glm::dvec3& dir) {
    const glm::dvec3 d = glm::normalize(dir);
    const glm::dvec3 x(1.0, 0.0, 0.0);
    const double c = glm::dot(x, d);
    if (c > 1.0 - 1e-12) return glm::dquat(1, 0, 0, 0);
    if (c < -1.0 + 1e-12) return glm::dquat(0, 0, 0, 1); // 180° about z
    return rotationBetween(x, d);
}

void checkFinitePositive(const char* field, double v) {
    if (!std::isfinite(v) || !(v > 0.0))
        throw std::invalid_argument(std::string(field) + " must be a finite number > 0");
}

} // namespace

double volumeFromMass(double massDa, double density) {
    return massDa * kDaltonGrams / density * 1e24;
}
double radiusFromMass(double massDa, double density) {
    return std::cbrt(3.0 * volumeFromMass(massDa, density) / (4.0 * kPi));
}

MoleculeShape parseMoleculeShape(const std::string& s) {
    if (s == "globular") return MoleculeShape::Globular;
    if (s == "sphere") return MoleculeShape::Sphere;
    if (s == "chain") return MoleculeShape::Chain;
    if (s == "trinodular") return MoleculeShape::Trinodular;
    if (s == "y") return MoleculeShape::YShaped;
    throw std::invalid_argument("unknown shape '" + s + "' (known: globular, sphere, chain, trinodular, y)");
}

const char* toString(MoleculeShape s) {
    switch (s) {
    case MoleculeShape::Globular:
        return "globular";
    case MoleculeShape::Sphere:
        return "sphere";
    case MoleculeShape::Chain:
        return "chain";
    case MoleculeShape::Trinodular:
        return "trinodular";
    case MoleculeShape::YShaped:
        return "y";
    }
    return "globular";
}

void validate(const ProceduralSpec& s) {
    checkFinitePositive("mass_da", s.massDa);
    if (s.massDa > kMaxProceduralMassDa)
        throw std::invalid_argument("mass_da " + std::to_string(s.massDa) + " exceeds the limit of 1e8 Da");
    checkFinitePositive("density", s.density);
    if (s.density < 0.1 || s.density > 10.0)
        throw std::invalid_argument("density must lie in [0.1, 10] g/cm^3");
    checkFinitePositive("atom_volume", s.atomVolume);
    if (s.atomVolume < 1.0 || s.atomVolume > 1e6)
        throw std::invalid_argument("atom_volume must lie in [1, 1e6] Å^3");
    if (!std::isfinite(s.roughness) || s.roughness < 0.0 || s.roughness > 100.0)
        throw std::invalid_argument("roughness must lie in [0, 100] Å");
    if (!std::isfinite(s.length) || s.length < 0.0 || s.length > 1e5)
        throw std::invalid_argument("length must lie in [0, 1e5] Å");
    if (s.subunits < 0 || s.subunits > 64) throw std::invalid_argument("subunits must lie in [0, 64]");
    if (proceduralAtomCount(s) > kMaxProceduralAtoms)
        throw std::invalid_argument("mass_da / atom_volume give " + std::to_string(proceduralAtomCount(s)) +
                                    " atoms, more than the limit of " + std::to_string(kMaxProceduralAtoms));
}

uint64_t proceduralAtomCount(const ProceduralSpec& s) {
    const double n = std::round(volumeFromMass(s.massDa, s.density) / s.atomVolume);
    if (!(n < 1e15)) return std::numeric_limits<uint64_t>::max();
    return std::max<uint64_t>(1, uint64_t(n));
}

PackedColor shadeColor(PackedColor c, double f) {
    const auto ch = [&](int shift) {
        const double v = double((c >> shift) & 0xff) * f;
        return uint32_t(std::clamp(std::lround(v), 0l, 255l)) << shift;
    };
    return ch(0) | ch(8) | ch(16) | (c & 0xff000000u);
}

MoleculeTemplate makeLobedMolecule(const std::string& name, const std::vector<Lobe>& lobesIn,
                                   const ProceduralSpec& spec) {
    validate(spec);
    if (lobesIn.empty()) throw std::invalid_argument("procedural molecule " + name + ": no lobes");
    const uint64_t target = proceduralAtomCount(spec);
    const double a = std::cbrt(spec.atomVolume);
    const double coarse = std::cbrt(spec.atomVolume / kHeavyAtomVolume);
    const Bumps bumps(spec.seed, 14.0 * std::max(1.0, coarse));

    std::vector<Lobe> lobes = lobesIn;
    std::vector<std::pair<double, glm::dvec3>> pts;
    for (int attempt = 0; attempt < 8; ++attempt) {
        // Each lobe's normalised radius q (1 on its surface) plus bumps in Å relative to
        // its size; the union is f = min over lobes. The `target` lowest-f lattice points
        // form the level set f ≤ τ: all lobes grown together until the count is exact.
        std::vector<glm::dmat3> inv;
        std::vector<double> scaleA;
        glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
        for (const auto& l : lobes) {
            const glm::dmat3 r = glm::mat3_cast(l.rotation);
            inv.push_back(glm::transpose(r));
            scaleA.push_back((l.semiAxes.x + l.semiAxes.y + l.semiAxes.z) / 3.0);
            const double reach =
                1.6 * std::max(l.semiAxes.x, std::max(l.semiAxes.y, l.semiAxes.z)) + spec.roughness;
            lo = glm::min(lo, l.centre - reach);
            hi = glm::max(hi, l.centre + reach);
        }
        const double fCover = 1.5; // every f ≤ fCover point lies inside the lattice box
        const auto f = [&](const glm::dvec3& p) {
            double best = std::numeric_limits<double>::max();
            const double b = spec.roughness > 0.0 ? spec.roughness * bumps(p) : 0.0;
            for (size_t i = 0; i < lobes.size(); ++i) {
                const glm::dvec3 local = inv[i] * (p - lobes[i].centre) / lobes[i].semiAxes;
                best = std::min(best, glm::length(local) + b / scaleA[i]);
            }
            return best;
        };
        const glm::ivec3 n = glm::ivec3(glm::ceil((hi - lo) / a)) + 1;
        pts.clear();
        for (int k = 0; k < n.z; ++k)
            for (int j = 0; j < n.y; ++j)
                for (int i = 0; i < n.x; ++i) {
                    const glm::dvec3 jitter(hashUnit(spec.seed, i, j, k, 1) - 0.5,
                                            hashUnit(spec.seed, i, j, k, 2) - 0.5,
                                            hashUnit(spec.seed, i, j, k, 3) - 0.5);
                    const glm::dvec3 p = lo + a * (glm::dvec3(i, j, k) + 0.6 * jitter);
                    const double v = f(p);
                    if (v <= fCover) pts.emplace_back(v, p);
                }
        if (pts.size() >= target) break;
        for (auto& l : lobes)
            l.semiAxes *= 1.3; // lobes far too small for the mass: grow, retry
        if (attempt == 7)
            throw std::runtime_error("procedural molecule " + name + ": could not fit the atoms");
    }
    std::nth_element(pts.begin(), pts.begin() + (target - 1), pts.end(),
                     [](const auto& x, const auto& y) { return x.first < y.first; });
    pts.resize(target);
    // Lattice order (deterministic, spatially coherent): sort by position.
    std::sort(pts.begin(), pts.end(), [](const auto& x, const auto& y) {
        if (x.second.z != y.second.z) return x.second.z < y.second.z;
        if (x.second.y != y.second.y) return x.second.y < y.second.y;
        return x.second.x < y.second.x;
    });

    MoleculeTemplate t;
    t.name = name;
    t.atoms.reserve(target);
    t.colors.reserve(target);
    t.elements.reserve(target);
    struct El {
        const char* name;
        float radius;
        double shade;
        double upTo;
    };
    static const El kElements[] = {{"C", 1.70f, 1.00, 0.62},
                                   {"N", 1.55f, 0.90, 0.79},
                                   {"O", 1.52f, 0.95, 0.99},
                                   {"S", 1.80f, 1.08, 1.01}};
    for (size_t i = 0; i < pts.size(); ++i) {
        const double u = hashUnit(spec.seed, int64_t(i), 7, 11, 4);
        const El* e = &kElements[0];
        for (const auto& c : kElements)
            if (u < c.upTo) {
                e = &c;
                break;
            }
        t.atoms.emplace_back(glm::vec3(pts[i].second), e->radius * float(coarse));
        t.colors.push_back(
            shadeColor(spec.color, e->shade * (0.97 + 0.06 * hashUnit(spec.seed, int64_t(i), 3, 5, 6))));
        t.elements.emplace_back(e->name);
    }
    t.computeBounds();
    return t;
}

MoleculeTemplate makeProceduralMolecule(const std::string& name, const ProceduralSpec& specIn) {
    validate(specIn);
    ProceduralSpec spec = specIn;
    Rng rng(uint64_t(spec.seed) * 0x2545F4914F6CDD1Dull + 17);
    const double V = volumeFromMass(spec.massDa, spec.density);
    const double req = std::cbrt(3.0 * V / (4.0 * kPi));
    std::vector<Lobe> lobes;
    const auto sphereLobe = [](glm::dvec3 c, double r) {
        Lobe l;
        l.centre = c;
        l.semiAxes = glm::dvec3(r);
        return l;
    };
    switch (spec.shape) {
    case MoleculeShape::Sphere: {
        lobes.push_back(sphereLobe(glm::dvec3(0.0), req));
        spec.roughness = std::min(spec.roughness, 0.5);
        break;
    }
    case MoleculeShape::Globular: {
        const int n = std::clamp(spec.subunits == 0 ? 1 : spec.subunits, 1, 8);
        const double rs = req / std::cbrt(double(n)) * 1.05;
        for (int i = 0; i < n; ++i) {
            glm::dvec3 ax(rng.uniform(0.8, 1.25), rng.uniform(0.8, 1.25), rng.uniform(0.8, 1.25));
            ax /= std::cbrt(ax.x * ax.y * ax.z);
            Lobe l;
            const double angle = 2.0 * kPi * i / n;
            l.centre =
                n == 1 ? glm::dvec3(0.0) : 0.62 * rs * glm::dvec3(std::cos(angle), std::sin(angle), 0.0);
            if (n == 2) l.centre = glm::dvec3((i == 0 ? -0.62 : 0.62) * rs, 0.0, 0.0);
            l.semiAxes = ax * rs;
            l.rotation = rng.rotation();
            lobes.push_back(l);
        }
        // Two small satellite lobes break the ellipsoid symmetry, as domains do.
        for (int i = 0; i < 2; ++i)
            lobes.push_back(sphereLobe(rng.unitVector() * (0.7 * req), 0.42 * req));
        break;
    }
    case MoleculeShape::Chain: {
        const int n = std::clamp(spec.subunits == 0 ? 6 : spec.subunits, 2, 64);
        const double rb = std::cbrt(3.0 * V / (4.0 * kPi * n));
        const double L = spec.length > 0.0 ? spec.length : 1.5 * rb * (n - 1);
        const double step = L / (n - 1);
        glm::dvec3 p(0.0), d(1.0, 0.0, 0.0);
        for (int i = 0; i < n; ++i) {
            lobes.push_back(sphereLobe(p, rb));
            const glm::dvec3 turn = rng.unitVector();
            d = glm::normalize(d + 0.45 * (turn - glm::dot(turn, d) * d));
            p += d * step;
        }
        break;
    }
    case MoleculeShape::Trinodular: {
        const double L = spec.length > 0.0 ? spec.length : 10.8 * req;
        const double rD = std::cbrt(3.0 * 0.3 * V / (4.0 * kPi)), rE = std::cbrt(3.0 * 0.2 * V / (4.0 * kPi));
        const double xD = 0.5 * L - rD;
        lobes.push_back(sphereLobe(glm::dvec3(0.0), rE));
        for (const double s : {-1.0, 1.0}) {
            lobes.push_back(sphereLobe(glm::dvec3(s * xD, 0.0, 0.0), rD));
            Lobe rod;
            const double half = 0.5 * xD;
            rod.centre = glm::dvec3(s * half, 0.0, 0.0);
            const double rr = std::sqrt(0.1 * V / (4.0 / 3.0 * kPi * half));
            rod.semiAxes = glm::dvec3(half, rr, rr);
            lobes.push_back(rod);
        }
        break;
    }
    case MoleculeShape::YShaped: {
        const int n = std::clamp(spec.subunits == 0 ? 1 : spec.subunits, 1, 12);
        const double vl = V / (3.0 * n);
        const double w = std::cbrt(vl / (4.0 / 3.0 * kPi * 1.7 * 0.7));
        const double half = 1.7 * w; // long semi-axis of each lobe
        const double rho0 = n == 1 ? -2.0 * half : 0.35 * half;
        for (int k = 0; k < n; ++k) {
            const double phi = 2.0 * kPi * k / n;
            const glm::dvec3 u(std::cos(phi), std::sin(phi), 0.0);
            const glm::dvec3 side(-u.y, u.x, 0.0);
            const double tilt = rng.uniform(-0.15, 0.15);
            Lobe fc;
            fc.centre = u * (rho0 + half);
            fc.semiAxes = glm::dvec3(half, w, 0.7 * w);
            fc.rotation = xTo(u);
            lobes.push_back(fc);
            const glm::dvec3 hinge = u * (rho0 + 2.0 * half);
            for (const double s : {-1.0, 1.0}) {
                const glm::dvec3 dir =
                    glm::normalize(u * std::cos(1.0) + side * (s * std::sin(1.0)) + glm::dvec3(0, 0, tilt));
                Lobe fab;
                fab.centre = hinge + dir * (half * 1.05);
                fab.semiAxes = glm::dvec3(half, w, 0.7 * w);
                fab.rotation = xTo(dir);
                lobes.push_back(fab);
            }
        }
        break;
    }
    }
    MoleculeTemplate t = makeLobedMolecule(name, lobes, spec);
    // Centre on the atoms' centroid so an instance's position is the molecule's centre.
    glm::dvec3 mean(0.0);
    for (const auto& at : t.atoms)
        mean += glm::dvec3(at);
    mean /= double(t.atoms.size());
    for (auto& at : t.atoms)
        at = glm::vec4(glm::vec3(glm::dvec3(at) - mean), at.w);
    t.computeBounds();
    return t;
}

MoleculeTemplate makeLipid(const std::string& name, PackedColor head, PackedColor tail) {
    MoleculeTemplate t;
    t.name = name;
    t.atoms = {glm::vec4(0.0f, 0.0f, 8.0f, 3.7f), glm::vec4(0.0f, 0.0f, 16.3f, 3.7f)};
    t.colors = {tail, head};
    t.elements = {"C", "P"};
    t.computeBounds();
    return t;
}

MoleculeTemplate assemble(const std::string& name, const MoleculeTemplate& unit,
                          const std::vector<std::pair<glm::dvec3, glm::dquat>>& placements) {
    MoleculeTemplate t;
    t.name = name;
    for (const auto& [pos, rot] : placements) {
        const glm::dmat3 m = glm::mat3_cast(rot);
        for (size_t i = 0; i < unit.atoms.size(); ++i) {
            const glm::dvec3 p = pos + m * glm::dvec3(unit.atoms[i]);
            t.atoms.emplace_back(glm::vec3(p), unit.atoms[i].w);
            t.colors.push_back(unit.colors[i]);
            t.elements.push_back(i < unit.elements.size() ? unit.elements[i] : std::string("C"));
        }
    }
    t.computeBounds();
    return t;
}

} // namespace semshade
