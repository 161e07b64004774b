// The object-space ground truth in double precision (ReferenceTracer.hpp).
#include "reference/ReferenceTracer.hpp"

#include "io/Progress.hpp"
#include "shared/frame_layout.h"
#include "shared/gbuffer_types.h"
#include "shared/regions.h"
#include "shared/view.h"
#include "task/TaskSystem.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <glm/gtc/quaternion.hpp>
#include <limits>
#include <stdexcept>

namespace semshade {

ReferenceMode parseReferenceMode(const std::string& name) {
    if (name == "matched") return ReferenceMode::Matched;
    if (name == "hit") return ReferenceMode::Hit;
    if (name == "unbounded") return ReferenceMode::Unbounded;
    throw std::invalid_argument("reference mode '" + name + "' is not one of {matched|hit|unbounded}");
}

const char* toString(ReferenceMode m) {
    static const char* names[] = {"matched", "hit", "unbounded"};
    return names[int(m)];
}

double ReferenceFrame::meanError() const {
    double sum = 0.0;
    size_t n = 0;
    for (size_t i = 0; i < surface.size(); ++i)
        if (surface[i]) sum += visibilityError[i], ++n;
    return n ? sum / double(n) : 0.0;
}

double ReferenceFrame::maxError() const {
    double m = 0.0;
    for (size_t i = 0; i < surface.size(); ++i)
        if (surface[i]) m = std::max(m, double(visibilityError[i]));
    return m;
}

namespace {

constexpr uint32_t kNone = 0xffffffffu;

// splitmix64: a fresh, well-mixed stream per pixel from (seed, pixel) alone.
struct Random {
    uint64_t state;
    uint64_t next() {
        uint64_t z = (state += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }
    double uniform() { return double(next() >> 11) * (1.0 / 9007199254740992.0); } // [0, 1)
};

// Duff et al.'s frame (as kernels/shared/occlusion_types.h); any orthonormal frame would do.
void basis(const glm::dvec3& n, glm::dvec3& t, glm::dvec3& b) {
    const double sg = std::copysign(1.0, n.z), a = -1.0 / (sg + n.z), c = n.x * n.y * a;
    t = {1.0 + sg * n.x * n.x * a, sg * c, -sg * n.x};
    b = {c, sg + n.y * n.y * a, -n.y};
}

// Entry/exit distances of the ray o + t d (d unit) through a sphere, in the form that keeps
// its precision far from the sphere (the perpendicular offset, not b² − c).
bool raySphere(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& c, double r, double& t0,
               double& t1) {
    const glm::dvec3 l = c - o;
    const double tc = glm::dot(l, d);
    const glm::dvec3 perp = l - tc * d;
    const double h2 = r * r - glm::dot(perp, perp);
    if (h2 < 0.0) return false;
    const double h = std::sqrt(h2);
    t0 = tc - h;
    t1 = tc + h;
    return true;
}

} // namespace

// Per-view data: every instance in view space, the instance BVH, levels and flags.
struct ReferenceTracer::Impl {
    Camera camera;
    Settings settings;
    std::vector<glm::dmat3> rotation; ///< template-local → view
    std::vector<glm::dvec3> translation;
    std::vector<glm::dvec4> bound;   ///< view-space bounding sphere
    std::vector<uint32_t> region[2]; ///< full id at the evaluated levels (kAtomLevel: per atom)
    std::vector<uint32_t> flags;
    Bvh instances;
    bool semantic = true, twoLevels = false;
    float t = 0.0f;
    bool occlusionOn = true;
    glm::dvec3 key{0.0};
};

// What one query asks: which levels are still open, which flag an occluder needs, and whose
// region (and sphere) the receiver is.
struct ReferenceTracer::Query {
    uint32_t need = 1;    ///< bit l: level l still to decide
    uint32_t flagBit = 0; ///< SEMSHADE_FLAG_CASTS_*
    uint32_t selfInstance = kNone, selfAtom = kNone;
    uint32_t self[2] = {0, 0}; ///< receiver's full region ids at the two levels
    const Scene* scene = nullptr;
    const uint32_t* regionTables[2] = {nullptr, nullptr}; ///< Impl::region (per-atom markers)

    /// Atom `a` of instance `inst` blocks: it decides the levels its whole instance counts for
    /// (`all`) and, where regions are atoms (`perAtom`), those whose atom region differs from the
    /// receiver's. Returns whether any level is still open in this instance.
    bool record(uint32_t inst, uint32_t a, uint32_t& all, uint32_t& perAtom, uint32_t& found) const {
        uint32_t m = all;
        for (uint32_t l = 0; l < 2; ++l)
            if ((perAtom & (1u << l)) &&
                RegionLevels::atomRegion(*scene, regionTables[l][inst], inst, a) != self[l])
                m |= 1u << l;
        found |= m;
        all &= ~found;
        perAtom &= ~found;
        return (all | perAtom) != 0;
    }
};

ReferenceTracer::ReferenceTracer(const Scene& scene) : scene_(scene), templateBvh_(scene.templates.size()) {
    for (size_t i = 0; i < scene.templates.size(); ++i) {
        const auto& atoms = scene.templates[i].atoms;
        std::vector<glm::vec3> lo(atoms.size()), hi(atoms.size());
        for (size_t a = 0; a < atoms.size(); ++a) {
            lo[a] = glm::vec3(atoms[a]) - atoms[a].w;
            hi[a] = glm::vec3(atoms[a]) + atoms[a].w;
        }
        templateBvh_[i].build(lo, hi);
    }
}

ReferenceTracer::~ReferenceTracer() = default;

size_t ReferenceTracer::bytes() const {
    size_t b = 0;
    for (const auto& t : templateBvh_)
        b += t.bytes();
    if (view_)
        b += view_->instances.bytes() +
             view_->rotation.size() * (sizeof(glm::dmat3) + 2 * sizeof(glm::dvec4) + 12);
    return b;
}

void ReferenceTracer::setView(const Camera& camera, const Settings& s) {
    auto v = std::make_unique<Impl>();
    const RegionLevels levels(scene_, s); // validates
    const LevelSelection sel = levels.select(camera.distance);
    const std::vector<uint32_t> nodeFlags = resolveRegionFlags(scene_, s);
    v->camera = camera;
    v->settings = s;
    v->semantic = s.mode == ShadingMode::Semantic;
    // As Renderer: without the region test both levels answer alike, so one is evaluated.
    v->twoLevels = v->semantic && sel.twoLevels();
    v->t = v->twoLevels ? sel.t : 0.0f;
    v->occlusionOn = s.mode != ShadingMode::Flat && s.occlusionStrength > 0.0f;
    const Vec3f k = s.key.unitDirection();
    v->key = glm::dvec3(k[0], k[1], k[2]);

    const size_t n = scene_.instances.size();
    const glm::dmat3 view = camera.viewRotation();
    v->rotation.resize(n);
    v->translation.resize(n);
    v->bound.resize(n);
    v->region[0].resize(n);
    v->region[1].resize(n);
    v->flags.resize(n);
    std::vector<glm::vec3> lo(n), hi(n);
    for (size_t i = 0; i < n; ++i) {
        const Instance& inst = scene_.instances[i];
        const MoleculeTemplate& tpl = scene_.templates[inst.templateIndex];
        v->rotation[i] = view * glm::mat3_cast(inst.rotation);
        v->translation[i] = camera.toView(inst.position);
        const glm::dvec3 c = v->rotation[i] * glm::dvec3(tpl.boundsCentre) + v->translation[i];
        const double r = tpl.atoms.empty() ? -1.0 : double(tpl.boundsRadius);
        v->bound[i] = glm::dvec4(c, r);
        lo[i] = glm::vec3(c - std::max(r, 0.0));
        hi[i] = glm::vec3(c + std::max(r, 0.0));
        v->region[0][i] = levels.instanceRegion(sel.levelK, uint32_t(i));
        v->region[1][i] = levels.instanceRegion(sel.levelK1, uint32_t(i));
        v->flags[i] = nodeFlags[inst.node];
    }
    v->instances.build(lo, hi, 2);
    view_ = std::move(v);
}

// Levels (bits of query.need) at which every atom of `instance` counts (return value), and
// those decided atom by atom (perAtom: the atom level, where each atom is its own region).
uint32_t ReferenceTracer::instanceMask(uint32_t instance, const Query& q, uint32_t& perAtom) const {
    perAtom = 0;
    if (!(view_->flags[instance] & q.flagBit) || view_->bound[instance].w < 0.0) return 0;
    if (!view_->semantic) return q.need;
    uint32_t all = 0;
    for (uint32_t l = 0; l < 2; ++l) {
        if (!(q.need & (1u << l))) continue;
        const uint32_t r = view_->region[l][instance];
        if (RegionLevels::perAtom(r))
            perAtom |= 1u << l;
        else if (r != q.self[l])
            all |= 1u << l;
    }
    return all;
}

uint32_t ReferenceTracer::pointOccluders(const glm::dvec3& q, const Query& query) const {
    uint32_t found = 0;
    view_->instances.visitPoint(q, [&](uint32_t inst) {
        uint32_t perAtom = 0;
        uint32_t all = instanceMask(inst, query, perAtom) & ~found;
        perAtom &= ~found;
        if (!(all | perAtom)) return true;
        const glm::dvec4& b = view_->bound[inst];
        const glm::dvec3 dc = q - glm::dvec3(b);
        if (glm::dot(dc, dc) > b.w * b.w) return true;
        const glm::dvec3 local = glm::transpose(view_->rotation[inst]) * (q - view_->translation[inst]);
        const auto& atoms = scene_.templates[scene_.instances[inst].templateIndex].atoms;
        templateBvh_[scene_.instances[inst].templateIndex].visitPoint(local, [&](uint32_t a) {
            const glm::dvec3 d = local - glm::dvec3(atoms[a]);
            const double r = atoms[a].w;
            if (glm::dot(d, d) >= r * r || (inst == query.selfInstance && a == query.selfAtom)) return true;
            return query.record(inst, a, all, perAtom, found);
        });
        return found != query.need;
    });
    return found;
}

uint32_t ReferenceTracer::rayBlockers(const glm::dvec3& o, const glm::dvec3& d, double tMax,
                                      const Query& query) const {
    uint32_t found = 0;
    double limit = tMax;
    view_->instances.visitRay(o, d, limit, [&](uint32_t inst) {
        uint32_t perAtom = 0;
        uint32_t all = instanceMask(inst, query, perAtom) & ~found;
        perAtom &= ~found;
        if (!(all | perAtom)) return true;
        const glm::dvec4& b = view_->bound[inst];
        double t0, t1;
        if (!raySphere(o, d, glm::dvec3(b), b.w, t0, t1) || t0 > tMax || t1 < 0.0) return true;
        const glm::dmat3 inv = glm::transpose(view_->rotation[inst]);
        const glm::dvec3 lo = inv * (o - view_->translation[inst]), ld = inv * d;
        const auto& atoms = scene_.templates[scene_.instances[inst].templateIndex].atoms;
        double localLimit = tMax;
        templateBvh_[scene_.instances[inst].templateIndex].visitRay(lo, ld, localLimit, [&](uint32_t a) {
            double a0, a1;
            if (inst == query.selfInstance && a == query.selfAtom) return true;
            if (!raySphere(lo, ld, glm::dvec3(atoms[a]), atoms[a].w, a0, a1) || a0 > tMax || a1 <= 0.0)
                return true;
            return query.record(inst, a, all, perAtom, found);
        });
        return found != query.need;
    });
    return found;
}

ReferenceTracer::Hit ReferenceTracer::closestHit(const glm::dvec3& o, const glm::dvec3& d,
                                                 double zMin) const {
    Hit best;
    double limit = std::numeric_limits<double>::infinity();
    view_->instances.visitRay(o, d, limit, [&](uint32_t inst) {
        const glm::dvec4& b = view_->bound[inst];
        double t0, t1;
        if (b.w < 0.0 || !raySphere(o, d, glm::dvec3(b), b.w, t0, t1) || t0 > limit || t1 < 0.0) return true;
        const glm::dmat3 inv = glm::transpose(view_->rotation[inst]);
        const glm::dvec3 lo = inv * (o - view_->translation[inst]), ld = inv * d;
        const uint32_t tplIndex = scene_.instances[inst].templateIndex;
        const auto& atoms = scene_.templates[tplIndex].atoms;
        templateBvh_[tplIndex].visitRay(lo, ld, limit, [&](uint32_t a) {
            double a0, a1;
            if (!raySphere(lo, ld, glm::dvec3(atoms[a]), atoms[a].w, a0, a1)) return true;
            // Front hits only, in front of the near plane (the G-buffer draws sphere fronts).
            if (a0 < 0.0 || a0 >= limit || o.z + a0 * d.z < zMin) return true;
            limit = a0;
            best.hit = true;
            best.instance = inst;
            best.atom = a;
            best.t = a0;
            return true;
        });
        return true;
    });
    if (best.hit) {
        best.point = o + best.t * d;
        const auto& atom = scene_.templates[scene_.instances[best.instance].templateIndex].atoms[best.atom];
        const glm::dvec3 centre =
            view_->rotation[best.instance] * glm::dvec3(atom) + view_->translation[best.instance];
        best.normal = glm::normalize(best.point - centre);
    }
    return best;
}

ReferenceSample ReferenceTracer::shade(const glm::dvec3& x, const glm::dvec3& n, uint32_t instance,
                                       uint32_t atom, ReferenceMode mode, int rays, uint64_t stream) const {
    if (!view_) throw std::logic_error("ReferenceTracer::shade before setView");
    const Impl& v = *view_;
    const Settings& s = v.settings;
    ReferenceSample out;
    const uint32_t flags = v.flags[instance];
    const uint32_t levelsUsed = v.twoLevels ? 3u : 1u;
    Query q;
    q.selfInstance = instance;
    q.selfAtom = atom;
    for (int l = 0; l < 2; ++l) {
        const uint32_t r = v.region[l][instance];
        q.self[l] = RegionLevels::atomRegion(scene_, r, instance, atom);
        q.regionTables[l] = v.region[l].data();
    }
    q.scene = &scene_;

    // The unoccluded environment's expectation, as the kernel's analytic environment.
    const double lerpA = 0.5 + n.y / 3.0;
    double env[3];
    for (int c = 0; c < 3; ++c) {
        env[c] = s.ambientIntensity * (s.groundColor[c] + (s.skyColor[c] - s.groundColor[c]) * lerpA);
        out.rgb[c] = env[c];
    }
    if (v.occlusionOn && (flags & SEMSHADE_FLAG_RECEIVES_OCCLUSION) && rays > 0) {
        q.need = levelsUsed;
        q.flagBit = SEMSHADE_FLAG_CASTS_OCCLUSION;
        glm::dvec3 T, B;
        basis(n, T, B);
        Random rng{stream * 0xd1342543de82ef95ull + 0x632be59bd9b4e019ull};
        const auto direction = [&] {
            const double r2 = rng.uniform(), phi = 2.0 * M_PI * rng.uniform(), rd = std::sqrt(r2);
            return T * (rd * std::cos(phi)) + B * (rd * std::sin(phi)) + n * std::sqrt(1.0 - r2);
        };
        const bool bounded = mode != ReferenceMode::Unbounded;
        const double inf = std::numeric_limits<double>::infinity();
        // Per ray: a_l (near direction unoccluded), y_l = a_l ω_y, b_l (far unoccluded), l = 0, 1.
        // Sums and cross sums of the six values give means and the sample covariance.
        constexpr int K = 6;
        double sum[K] = {}, cross[K][K] = {};
        const auto occluded = [&](double R, double& wy) -> uint32_t {
            const glm::dvec3 w = direction();
            wy = w.y;
            if (mode == ReferenceMode::Matched) return pointOccluders(x + rng.uniform() * R * w, q);
            return rayBlockers(x, w, R, q);
        };
        for (int i = 0; i < rays; ++i) {
            double wy = 0.0, unused = 0.0;
            const uint32_t near = occluded(bounded ? s.nearRadius : inf, wy);
            const uint32_t far = bounded ? occluded(s.farRadius, unused) : 0u;
            double val[K];
            for (int l = 0; l < 2; ++l) {
                const double a = (near >> l) & 1u ? 0.0 : 1.0;
                val[3 * l] = a;
                val[3 * l + 1] = a * wy;
                val[3 * l + 2] = (far >> l) & 1u ? 0.0 : 1.0;
            }
            for (int a = 0; a < K; ++a) {
                sum[a] += val[a];
                for (int b = a; b < K; ++b)
                    cross[a][b] += val[a] * val[b];
            }
        }
        const double N = rays;
        double mean[K];
        for (int a = 0; a < K; ++a)
            mean[a] = sum[a] / N;
        const double t = v.twoLevels ? v.t : 0.0, st = std::clamp(double(s.occlusionStrength), 0.0, 1.0);
        double V = 0.0, rgb[3] = {0, 0, 0}, grad[K] = {};
        for (int l = 0; l < 2; ++l) {
            const double w = l == 0 ? 1.0 - t : t;
            if (w == 0.0) continue;
            const double A = mean[3 * l], Y = mean[3 * l + 1], Bf = mean[3 * l + 2];
            V += w * A * Bf;
            grad[3 * l] += st * w * Bf; // ∂V'/∂A
            grad[3 * l + 2] += st * w * A;
            for (int c = 0; c < 3; ++c)
                rgb[c] += w * s.ambientIntensity * Bf *
                          (A * 0.5 * (s.groundColor[c] + s.skyColor[c]) +
                           Y * 0.5 * (s.skyColor[c] - s.groundColor[c]));
        }
        out.visibility = 1.0 - st * (1.0 - V);
        for (int c = 0; c < 3; ++c)
            out.rgb[c] = env[c] + st * (rgb[c] - env[c]);
        // Delta method: Var(V') ≈ gᵀ Σ g / N with Σ the per-ray sample covariance.
        double var = 0.0;
        if (rays > 1)
            for (int a = 0; a < K; ++a)
                for (int b = 0; b < K; ++b) {
                    const int i = std::min(a, b), j = std::max(a, b);
                    const double cov = (cross[i][j] - N * mean[i] * mean[j]) / (N - 1.0);
                    var += grad[a] * grad[b] * cov;
                }
        out.error = std::sqrt(std::max(var, 0.0) / N);
    }

    const bool shadowOn = s.mode != ShadingMode::Flat && s.shadowStrength > 0.0f && s.key.intensity > 0.0f &&
                          glm::dot(v.key, v.key) > 0.0;
    if (shadowOn && (flags & SEMSHADE_FLAG_RECEIVES_SHADOW)) {
        q.need = levelsUsed;
        q.flagBit = SEMSHADE_FLAG_CASTS_SHADOW;
        const uint32_t blocked = rayBlockers(x, v.key, std::max(0.0, double(s.shadowMaxDistance)), q);
        const double t = v.twoLevels ? v.t : 0.0;
        out.shadow = (1.0 - t) * double(blocked & 1u) + (v.twoLevels ? t * double((blocked >> 1) & 1u) : 0.0);
    }
    return out;
}

ReferenceFrame ReferenceTracer::render(int width, int height, const ReferenceOptions& o) const {
    if (!view_) throw std::logic_error("ReferenceTracer::render before setView");
    if (width < 1 || height < 1) throw std::invalid_argument("reference image size must be positive");
    if (o.rays < 1) throw std::invalid_argument("reference rays must be at least 1");
    const auto start = std::chrono::steady_clock::now();
    const Camera& cam = view_->camera;
    ReferenceFrame f;
    f.width = width;
    f.height = height;
    f.mode = o.mode;
    f.rays = o.rays;
    const size_t n = size_t(width) * height;
    f.surface.assign(n, 0);
    f.instance.assign(n, SEMSHADE_BACKGROUND);
    f.atom.assign(n, SEMSHADE_BACKGROUND);
    f.depth.assign(n, 0.0f);
    f.visibility.assign(n, 1.0f);
    f.visibilityError.assign(n, 0.0f);
    f.shadow.assign(n, 0.0f);
    f.occlusionRgb.assign(3 * n, 0.0f);
    const double half = cam.orthographic ? cam.orthoHalfHeight : cam.tanHalfFovY;
    const double sx = half * double(width) / height, sy = half;

    // Rows are tasks (task/TaskSystem.hpp); every pixel has its own seed and writes only its
    // own outputs, so the image does not depend on the threads.
    ProgressStep step = startStep(o.progress, o.progressName, uint64_t(height), "rows");
    const auto work = [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y, step.advance(1)) {
            for (int x = 0; x < width; ++x) {
                const size_t i = size_t(y) * width + x;
                // The kernels' pixel-centre rays (shared/view.h), in double.
                const double u = SEMSHADE_PIXEL_U(double, x, width, sx, cam.pixelJitterX);
                const double vv = SEMSHADE_PIXEL_V(double, y, height, sy, cam.pixelJitterY);
                const glm::dvec3 origin = cam.orthographic ? glm::dvec3(u, vv, 0.0) : glm::dvec3(0.0);
                const glm::dvec3 dir =
                    cam.orthographic ? glm::dvec3(0, 0, 1) : glm::normalize(glm::dvec3(u, vv, 1.0));
                const Hit h = closestHit(origin, dir, cam.nearClip);
                if (!h.hit) continue;
                const ReferenceSample r = shade(h.point, h.normal, h.instance, h.atom, o.mode, o.rays,
                                                o.seed * 0x9e3779b97f4a7c15ull + i);
                f.surface[i] = 1;
                f.instance[i] = h.instance;
                f.atom[i] = h.atom;
                f.depth[i] = float(h.point.z);
                f.visibility[i] = float(r.visibility);
                f.visibilityError[i] = float(r.error);
                f.shadow[i] = float(r.shadow);
                for (int c = 0; c < 3; ++c)
                    f.occlusionRgb[3 * i + c] = float(r.rgb[c]);
            }
        }
    };
    task::withThreads(o.threads, [&] { task::forChunks(height, 1, work); });
    step.set(uint64_t(height));
    step.done(std::to_string(width) + "x" + std::to_string(height) + " pixels, " + std::to_string(o.rays) +
              " rays per pixel and radius");
    f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return f;
}

} // namespace semshade
