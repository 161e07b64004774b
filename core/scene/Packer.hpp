// A small deterministic cellPACK-like packer: places molecule instances into volumes without
// overlaps. Overlap is tested on per-template collision proxies (a few spheres enclosing the
// atoms, far cheaper than atoms) against a spatial hash grid of everything placed so far.
// Volumes are signed distance functions, so shells, cones and differences compose.
//
// Same seed, same requests, same order → bit-identical scene (own RNG, no std distributions,
// whose output differs between standard libraries).
#pragma once

#include "scene/Scene.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

namespace semshade {

class ProgressStep;

/// splitmix64: tiny, fast, identical on every platform.
class Rng {
  public:
    explicit Rng(uint64_t seed = 1) : state_(seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull) {}
    uint64_t next() {
        uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    double uniform() { return double(next() >> 11) * 0x1.0p-53; } ///< [0, 1)
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    uint32_t below(uint32_t n) { return uint32_t((next() >> 32) * n >> 32); } ///< [0, n)
    double normal();                                                          ///< N(0, 1)
    glm::dvec3 unitVector();
    glm::dquat rotation(); ///< uniformly distributed (Shoemake)
    /// Independent stream for a sub-task, so adding draws in one task never shifts another.
    Rng fork(uint64_t salt) { return Rng(next() ^ (salt * 0xD1B54A32D192ED03ull)); }

  private:
    uint64_t state_;
};

/// Shortest rotation taking unit vector `from` to unit vector `to` (not exactly opposite).
glm::dquat rotationBetween(const glm::dvec3& from, const glm::dvec3& to);
/// Rotation taking +z to `dir` (unit), then spun by `spin` radians about it.
glm::dquat alignZ(const glm::dvec3& dir, double spin = 0.0);

struct Aabb {
    glm::dvec3 min{0.0}, max{0.0};
};

/// A region of space as a signed distance: negative inside. Compose with Subtract/Intersect.
class Volume {
  public:
    virtual ~Volume() = default;
    /// Signed distance (Å); exact or a conservative bound where noted. < 0 inside.
    virtual double distance(const glm::dvec3& p) const = 0;
    virtual Aabb bounds() const = 0;
    /// Volume in Å^3 (analytic where cheap, otherwise a fixed-seed Monte Carlo estimate).
    virtual double volume() const;
    /// Outward normal (gradient of the distance).
    glm::dvec3 normal(const glm::dvec3& p) const;
    bool containsSphere(const glm::dvec3& c, double r) const { return distance(c) <= -r; }
    /// Uniform point inside; rejection sampling from bounds(); throws if the volume looks empty.
    virtual glm::dvec3 sample(Rng& rng) const;
};
using VolumePtr = std::shared_ptr<const Volume>;

VolumePtr boxVolume(const glm::dvec3& min, const glm::dvec3& max);
VolumePtr sphereVolume(const glm::dvec3& centre, double radius);
/// Spherical shell rInner ≤ |p − centre| ≤ rOuter.
VolumePtr shellVolume(const glm::dvec3& centre, double rInner, double rOuter);
/// Solid "round cone": the convex hull of a sphere (a, ra) and a sphere (b, rb).
VolumePtr roundConeVolume(const glm::dvec3& a, double ra, const glm::dvec3& b, double rb);
/// Shell about a round cone's surface: lo ≤ distance to its surface ≤ hi (lo < 0 is inside).
VolumePtr roundConeShellVolume(const glm::dvec3& a, double ra, const glm::dvec3& b, double rb, double lo,
                               double hi);
VolumePtr subtractVolume(VolumePtr a, VolumePtr b); ///< in a, not in b
/// Exact signed distance to a round cone (Quilez), shared by the volume and its users.
double roundConeDistance(const glm::dvec3& p, const glm::dvec3& a, double ra, const glm::dvec3& b, double rb);

/// Spheres (template-local xyz + radius) enclosing every atom of a template: the atoms
/// themselves for tiny templates, the bounding sphere for ball-like ones, otherwise k-means
/// clusters of atoms (one per ~2000 Å^3) with radii that reach each member atom's surface.
/// Needs t.computeBounds().
std::vector<glm::vec4> makeCollisionProxy(const MoleculeTemplate& t, int maxSpheres = 64);

enum class Orientation {
    Random,  ///< uniform random rotation
    Normal,  ///< template +z along the volume's outward normal, random spin about it
    Radial,  ///< template +z along the direction from PackRequest::centre, random spin
    Upright, ///< template +z along +z, random spin (rarely useful; for tests)
};

enum class Containment {
    Whole,  ///< every collision sphere inside the volume
    Centre, ///< only the placement point inside (surface layers that stick out)
};

struct PackRequest {
    uint32_t templateIndex = 0;
    uint32_t node = 0;
    int count = 0;
    VolumePtr volume;
    Orientation orientation = Orientation::Random;
    glm::dvec3 centre{0.0}; ///< for Orientation::Radial
    Containment containment = Containment::Whole;
    VolumePtr within; ///< optional: the molecule's bounding sphere must lie inside this volume
    PackedColor color = 0;
    int attempts = 80; ///< tries per copy before it counts as not placed
    /// Stop trying this request after this many consecutive copies failed (0: never). Once a
    /// volume is full every further copy costs `attempts` failed tries, so a recipe asking for
    /// far more than fits would otherwise run for minutes to place nothing more.
    int giveUpAfter = 0;
    /// Å by which collision spheres may interpenetrate. Proxies reach a few Å past the atoms,
    /// so a small tolerance packs denser while atoms still (almost) never touch.
    double tolerance = 0.0;
};

struct PackOutcome {
    uint32_t templateIndex = 0;
    uint32_t node = 0;
    int requested = 0;
    int placed = 0;
    bool gaveUp = false; ///< stopped after PackRequest::giveUpAfter consecutive failures
};

class Packer {
  public:
    /// Places into `scene`, which must already hold the templates; `cell` is the hash-grid
    /// cell size in Å (about the typical proxy sphere diameter).
    explicit Packer(Scene& scene, double cell = 24.0);

    /// Overrides a template's collision proxy (e.g. the beads of a long chain).
    void setProxy(uint32_t templateIndex, std::vector<glm::vec4> spheres);
    const std::vector<glm::vec4>& proxy(uint32_t templateIndex);

    /// Whether the template at (position, rotation) overlaps nothing placed so far by more
    /// than `tolerance` Å (proxy sphere interpenetration depth).
    bool fits(uint32_t templateIndex, const glm::dvec3& position, const glm::dquat& rotation,
              double tolerance = 0.0);
    /// Whether one world-space sphere overlaps nothing placed so far.
    bool sphereFits(const glm::dvec3& centre, double radius, double tolerance = 0.0) const;
    /// Places it if it fits; returns the new instance's index or -1.
    int tryPlace(uint32_t templateIndex, uint32_t node, const glm::dvec3& position,
                 const glm::dquat& rotation, PackedColor color = 0, double tolerance = 0.0);

    /// Random sequential placement: size classes largest first, copies of one class
    /// interleaved at random (as cellPACK's priority-weighted picking); each request draws
    /// positions from its own forked stream. Outcomes in the order of `requests`. `progress`
    /// (optional) advances by one per copy tried and gets the copies as its total. With
    /// `stopAtFirstGiveUp` the whole pack ends when any request gives up (its caller is going
    /// to refuse the result anyway); otherwise only that request stops.
    std::vector<PackOutcome> pack(const std::vector<PackRequest>& requests, Rng& rng,
                                  ProgressStep* progress = nullptr, bool stopAtFirstGiveUp = false);

  private:
    struct Key {
        int32_t x, y, z;
        bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
    };
    struct KeyHash {
        size_t operator()(const Key& k) const {
            return size_t((uint64_t(uint32_t(k.x)) * 0x9E3779B1u) ^
                          (uint64_t(uint32_t(k.y)) * 0x85EBCA77u << 1) ^
                          (uint64_t(uint32_t(k.z)) * 0xC2B2AE3Du << 2));
        }
    };
    Key keyOf(const glm::dvec3& p) const;
    void transformProxy(uint32_t templateIndex, const glm::dvec3& position, const glm::dquat& rotation,
                        std::vector<glm::dvec4>& out);
    bool overlaps(const std::vector<glm::dvec4>& world, double tolerance) const;
    void insert(const std::vector<glm::dvec4>& world);

    Scene& scene_;
    double cell_, invCell_;
    std::vector<std::vector<glm::vec4>> proxies_;
    std::vector<bool> haveProxy_;
    std::vector<glm::dvec4> spheres_;
    std::unordered_map<Key, std::vector<uint32_t>, KeyHash> grid_;
    std::vector<glm::dvec4> scratch_;
};

} // namespace semshade
