// OcclusionPass against a double-precision host reference of the same estimator: the same
// sample points (kernels/shared/sampling.h, bit-identical integer sequences and rotations),
// mapped to directions and tested against the same uploaded depthRegion in double. The
// reference maps φ with cos/sin directly, not the kernel's angle sums, and builds no table.
// A sample whose outcome float arithmetic cannot decide (depth within a band of the bias or
// the radius, a projection within a band of a pixel edge whose two pixels disagree, a point at
// the near plane) makes its pixel "ambiguous": such pixels are excluded and counted; every
// other pixel must match to float rounding. Every test runs both lane widths (16: float16 per
// work-item, 1: the per-pixel GPU variant) on the test device.
#include "TestDevice.hpp"
#include "passes/OcclusionPass.hpp"
#include "shared/sampling.h"
#include "support/SyntheticFrame.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <gtest/gtest.h>
#include <memory>
#include <sstream>

namespace semshade {
namespace {

using test::HostFrame;
using test::Primitive;

std::vector<cl::Context*> contexts() {
    return test::bothLaneWidths();
}

struct Options {
    float t = 0.0f;
    int twoLevels = -1; ///< -1: as test::frameInputs derives it from t
    bool semantic = true;
    uint32_t frameIndex = 0;
    std::string buildOptions;
};

struct DeviceResult {
    std::vector<float> out;       ///< 4 planes
    std::vector<uint32_t> packed; ///< depthRegion as uploaded (uint2 interleaved)
    std::vector<cl::LaunchRecord> launches;
};

FrameInputs inputsFor(const HostFrame& f, const GBuffer& g, const RegionBuffers& r, const Options& o) {
    FrameInputs in = test::frameInputs(f, g, r, o.t);
    if (o.twoLevels >= 0) in.twoLevels = o.twoLevels != 0;
    in.semantic = o.semantic;
    in.frameIndex = o.frameIndex;
    return in;
}

DeviceResult runDevice(cl::Context& ctx, const HostFrame& f, const Settings& s, const Options& o = {}) {
    GBuffer g;
    RegionBuffers r;
    test::upload(ctx, f, g, r);
    OcclusionPass pass(ctx, o.buildOptions);
    cl::Buffer out;
    ctx.clearLaunches();
    pass.run(inputsFor(f, g, r, o), s, out);
    ctx.finish();
    DeviceResult res;
    res.launches = ctx.launches();
    res.out = ctx.read<float>(out, 4 * f.size.plane());
    res.packed = ctx.read<uint32_t>(r.depthRegion, 2 * f.size.plane());
    return res;
}

// ---- the double-precision reference ---------------------------------------------------------

struct RefPixel {
    double rgb[3] = {0, 0, 0};
    double v = 1;
    bool ambiguous = false;
};

struct Tally {
    double vis[2] = {0, 0}, sumY[2] = {0, 0};
};

double bitsToFloat(uint32_t b) {
    float f;
    std::memcpy(&f, &b, 4);
    return f;
}

/// Duff et al.'s frame, as semshade_basis_l, in double.
void basis(const glm::dvec3& n, glm::dvec3& t, glm::dvec3& b) {
    const double sg = std::copysign(1.0, n.z), a = -1.0 / (sg + n.z), c = n.x * n.y * a;
    t = {1.0 + sg * n.x * n.x * a, sg * c, -sg * n.x};
    b = {c, sg + n.y * n.y * a, -n.y};
}

class Reference {
  public:
    Reference(const HostFrame& f, const std::vector<uint32_t>& packed, const Settings& s,
              const FrameInputs& in)
        : f_(f), packed_(packed), s_(s), P_(OcclusionPass::params(in, s)),
          two_(OcclusionPass::usesTwoLevels(in)), frameIndex_(in.frameIndex) {}

    RefPixel pixel(int x, int y) const {
        RefPixel out;
        const size_t i = size_t(y) * f_.size.pitch + x;
        if (packed_[2 * i] == SEMSHADE_FAR_DEPTH_BITS) return out; // background: V 1, rgb 0
        const glm::dvec3 n = f_.normalAt(x, y);
        const double lerpA = 0.5 + n.y / 3.0;
        double env[3];
        for (int c = 0; c < 3; ++c) {
            env[c] = P_.ambient * (P_.ground[c] + (P_.sky[c] - P_.ground[c]) * lerpA);
            out.rgb[c] = env[c];
        }
        if (!(f_.flags[i] & SEMSHADE_FLAG_RECEIVES_OCCLUSION) || P_.samples == 0) return out;

        const double z = bitsToFloat(packed_[2 * i]);
        const double u = ((x + 0.5) * (2.0 / f_.size.width) - 1.0) * P_.view.sx;
        const double v = (1.0 - (y + 0.5) * (2.0 / f_.size.height)) * P_.view.sy;
        const glm::dvec3 X = P_.view.orthographic ? glm::dvec3(u, v, z) : glm::dvec3(u * z, v * z, z);
        const uint32_t reg = packed_[2 * i + 1];
        const uint32_t self[2] = {P_.semantic ? reg & 0xffffu : 0x10000u, P_.semantic ? reg >> 16 : 0x10000u};
        const Tally tn = radius(X, n, x, y, SEMSHADE_SALT_NEAR, P_.nearRadius, self, out.ambiguous);
        const Tally tf = radius(X, n, x, y, SEMSHADE_SALT_FAR, P_.farRadius, self, out.ambiguous);

        double V[2], rgb[2][3];
        for (int l = 0; l < 2; ++l) {
            const double N = P_.samples, vFar = tf.vis[l] / N;
            V[l] = tn.vis[l] / N * vFar;
            for (int c = 0; c < 3; ++c)
                rgb[l][c] = P_.ambient / N * vFar *
                            (tn.vis[l] * 0.5 * (P_.ground[c] + P_.sky[c]) +
                             tn.sumY[l] * 0.5 * (P_.sky[c] - P_.ground[c]));
        }
        const double t = two_ ? P_.t : (P_.levelShift == 16 ? 1.0 : 0.0);
        const double s = P_.strength;
        out.v = 1 - s * (1 - ((1 - t) * V[0] + t * V[1]));
        for (int c = 0; c < 3; ++c)
            out.rgb[c] = env[c] + s * ((1 - t) * rgb[0][c] + t * rgb[1][c] - env[c]);
        return out;
    }

    const SemshadeOcclusionParams& params() const { return P_; }

  private:
    Tally radius(const glm::dvec3& X, const glm::dvec3& n, int x, int y, uint32_t salt, double R,
                 const uint32_t self[2], bool& ambiguous) const {
        Tally t;
        glm::dvec3 T, B;
        basis(n, T, B);
        const uint32_t h = s_.halton ? 1u : 0u;
        uint32_t rho[3] = {0, 0, 0};
        if (P_.rotate)
            for (uint32_t d = 0; d < 3; ++d)
                rho[d] = semshade_pixel_rotation(uint32_t(x), uint32_t(y), salt, d);
        const double W = f_.size.width, H = f_.size.height;
        for (uint32_t k = 0; k < P_.samples; ++k) {
            const uint32_t index = semshade_sequence_index(k, P_.samples, frameIndex_);
            const double r2 = semshade_unit(semshade_sequence(index, 0, h) + rho[0]);
            const double phi =
                2 * M_PI * (double(semshade_unit(semshade_sequence(index, 1, h))) + semshade_unit(rho[1]));
            const double lambda = semshade_unit(semshade_sequence(index, 2, h) + rho[2]);
            const double rd = std::sqrt(r2);
            const glm::dvec3 w = T * (rd * std::cos(phi)) + B * (rd * std::sin(phi)) + n * std::sqrt(1 - r2);
            const glm::dvec3 q = X + lambda * R * w;

            bool occ[2] = {false, false};
            const double bandZ = 4e-6 * std::abs(q.z) + 2e-5 * R, bandPx = 5e-4;
            if (std::abs(q.z - P_.view.nearZ) < bandZ) ambiguous = true;
            if (q.z > P_.view.nearZ) {
                const double iz = P_.view.orthographic ? 1.0 : 1.0 / q.z;
                const double fx = (q.x * iz / P_.view.sx + 1) * 0.5 * W;
                const double fy = (1 - q.y * iz / P_.view.sy) * 0.5 * H;
                // At an image edge the sample may fall either side: only an occluder there matters.
                if (std::abs(fx) < bandPx || std::abs(fx - W) < bandPx || std::abs(fy) < bandPx ||
                    std::abs(fy - H) < bandPx) {
                    bool edge[2];
                    decide(std::clamp(int(fx), 0, int(W) - 1), std::clamp(int(fy), 0, int(H) - 1), q.z, R,
                           self, edge, ambiguous);
                    if (edge[0] || edge[1]) ambiguous = true;
                }
                if (fx >= 0 && fx < W && fy >= 0 && fy < H) {
                    const int px = int(fx), py = int(fy);
                    decide(px, py, q.z, R, self, occ, ambiguous);
                    // A projection this close to a pixel edge may land in the neighbour.
                    const int nx = fx - px < bandPx ? px - 1 : fx - px > 1 - bandPx ? px + 1 : px;
                    const int ny = fy - py < bandPx ? py - 1 : fy - py > 1 - bandPx ? py + 1 : py;
                    for (const auto& [ax, ay] : {std::pair{nx, py}, std::pair{px, ny}, std::pair{nx, ny}}) {
                        if ((ax == px && ay == py) || ax < 0 || ay < 0 || ax >= W || ay >= H) continue;
                        bool alt[2];
                        decide(ax, ay, q.z, R, self, alt, ambiguous);
                        if (alt[0] != occ[0] || alt[1] != occ[1]) ambiguous = true;
                    }
                }
            }
            for (int l = 0; l < 2; ++l)
                if (!occ[l]) {
                    t.vis[l] += 1;
                    t.sumY[l] += w.y;
                }
        }
        return t;
    }

    void decide(int px, int py, double qz, double R, const uint32_t self[2], bool occ[2],
                bool& ambiguous) const {
        const size_t i = size_t(py) * f_.size.pitch + px;
        const double delta = qz - bitsToFloat(packed_[2 * i]);
        const double band = 4e-6 * std::abs(qz) + 2e-5 * R;
        const bool geom = delta > P_.bias && delta < R;
        const bool edge = std::abs(delta - P_.bias) < band || std::abs(delta - R) < band;
        const uint32_t reg = packed_[2 * i + 1];
        for (int l = 0; l < 2; ++l) {
            const uint32_t r = (l == 0 ? reg : reg >> 16) & 0xffffu;
            const bool regionOk = r != 0 && r != self[l];
            occ[l] = geom && regionOk;
            const bool used = two_ || (P_.levelShift == 16) == (l == 1);
            if (edge && regionOk && used) ambiguous = true;
        }
    }

    const HostFrame& f_;
    const std::vector<uint32_t>& packed_;
    const Settings& s_;
    SemshadeOcclusionParams P_;
    bool two_;
    uint32_t frameIndex_;
};

std::vector<RefPixel> reference(const HostFrame& f, const DeviceResult& d, const Settings& s,
                                const Options& o) {
    GBuffer g; // only for FrameInputs' references; params() reads view, t and flags
    RegionBuffers r;
    const Reference ref(f, d.packed, s, inputsFor(f, g, r, o));
    std::vector<RefPixel> out(size_t(f.size.width) * f.size.height);
    for (int y = 0; y < f.size.height; ++y)
        for (int x = 0; x < f.size.width; ++x)
            out[size_t(y) * f.size.width + x] = ref.pixel(x, y);
    return out;
}

float at(const DeviceResult& d, const HostFrame& f, int x, int y, int c) {
    return d.out[c * f.size.plane() + size_t(y) * f.size.pitch + x];
}

/// Every value of the buffer (padding included) finite, V in [0, 1], rgb in [0, max env].
void expectFiniteAndInRange(const DeviceResult& d, const HostFrame& f, const Settings& s) {
    const double maxEnv =
        s.ambientIntensity * std::max(*std::max_element(s.skyColor.begin(), s.skyColor.end()),
                                      *std::max_element(s.groundColor.begin(), s.groundColor.end()));
    int bad = 0;
    std::ostringstream first;
    for (int c = 0; c < 4; ++c)
        for (int y = 0; y < f.size.paddedHeight; ++y)
            for (int x = 0; x < f.size.pitch; ++x) {
                const float v = at(d, f, x, y, c);
                const double hi = c == 3 ? 1.0 : maxEnv * (1 + 1e-5) + 1e-6;
                if (std::isfinite(v) && v >= 0.0f && v <= hi) continue;
                if (bad++ < 5) first << " (" << x << "," << y << ") plane " << c << " = " << v << ";";
            }
    EXPECT_EQ(bad, 0) << "values not finite or out of range:" << first.str();
}

/// Device vs reference on every unambiguous pixel; names the worst pixels.
void expectMatchesReference(const DeviceResult& d, const HostFrame& f, const std::vector<RefPixel>& ref,
                            double tol = 2e-5, double maxAmbiguous = 0.02) {
    int ambiguous = 0, bad = 0;
    double worst = 0;
    std::ostringstream msg;
    for (int y = 0; y < f.size.height; ++y)
        for (int x = 0; x < f.size.width; ++x) {
            const RefPixel& r = ref[size_t(y) * f.size.width + x];
            if (r.ambiguous) {
                ++ambiguous;
                continue;
            }
            const double want[4] = {r.rgb[0], r.rgb[1], r.rgb[2], r.v};
            for (int c = 0; c < 4; ++c) {
                const double err = std::abs(at(d, f, x, y, c) - want[c]);
                worst = std::max(worst, err);
                if (err > tol && bad++ < 6)
                    msg << " (" << x << "," << y << ") plane " << c << ": got " << at(d, f, x, y, c)
                        << " want " << want[c] << ";";
            }
        }
    EXPECT_EQ(bad, 0) << "worst error " << worst << ":" << msg.str();
    EXPECT_LE(ambiguous, maxAmbiguous * f.size.width * f.size.height) << ambiguous << " ambiguous pixels";
}

void checkAll(const DeviceResult& d, const HostFrame& f, const Settings& s, const Options& o = {}) {
    expectFiniteAndInRange(d, f, s);
    expectMatchesReference(d, f, reference(f, d, s, o));
}

std::string lanesTrace(const cl::Context& c) {
    return "lanes " + std::to_string(c.lanes());
}

// ---- scenes ------------------------------------------------------------------------------------

constexpr int kW = 128, kH = 96;

Primitive plane(glm::dvec3 point, glm::dvec3 normal, uint32_t region = 1, uint32_t regionNext = 1) {
    Primitive p;
    p.kind = Primitive::Plane;
    p.centre = point;
    p.normal = glm::normalize(normal);
    p.region = region;
    p.regionNext = regionNext;
    return p;
}

Primitive sphere(glm::dvec3 c, double r, uint32_t region = 2, uint32_t regionNext = 2) {
    Primitive p;
    p.centre = c;
    p.radius = r;
    p.region = region;
    p.regionNext = regionNext;
    return p;
}

/// A ground plane seen obliquely with a sphere (radius 8) resting on it at (0, -10, 60).
const glm::dvec3 kGroundNormal = glm::normalize(glm::dvec3(0, 1, -0.5));
const glm::dvec3 kContact{0, -10, 60};
std::vector<Primitive> sphereOnPlane(uint32_t sphereRegion = 2, uint32_t sphereNext = 2) {
    return {plane(kContact, kGroundNormal),
            sphere(kContact + 8.0 * kGroundNormal, 8.0, sphereRegion, sphereNext)};
}

Settings sceneSettings() {
    Settings s;
    s.nearRadius = 3.0f;
    s.farRadius = 12.0f;
    s.occlusionBias = 0.2f;
    return s;
}

/// The camera inside a sphere of radius R: the G-buffer sees its inner surface, normals facing
/// the eye (as gbuffer.cl writes it). Left and right halves are regions 1 and 2.
HostFrame insideSphere(int w, int h, double R) {
    HostFrame f = test::raycast(w, h, {});
    const size_t plane = f.size.plane();
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const glm::dvec3 d{((x + 0.5) * 2.0 / w - 1.0) * f.view.sx,
                               (1.0 - (y + 0.5) * 2.0 / h) * f.view.sy, 1.0};
            const glm::dvec3 p = d * (R / glm::length(d)), n = -p / R;
            const size_t k = size_t(y) * f.size.pitch + x;
            f.depth[k] = float(p.z);
            for (int c = 0; c < 3; ++c) {
                f.position[k + c * plane] = float(p[c]);
                f.normal[k + c * plane] = float(n[c]);
            }
            f.region[k] = f.regionNext[k] = p.x < 0 ? 1 : 2;
            f.flags[k] = 15;
            f.albedo[k] = 0xffffffffu;
            f.instance[k] = 0;
        }
    return f;
}

/// Visibility of plane pixels (instance 0) within / beyond a distance of the contact point.
struct PlaneStats {
    float minNear = 1, minFar = 1;
};
PlaneStats planeStats(const DeviceResult& d, const HostFrame& f, double nearDist, double farDist) {
    PlaneStats st;
    for (int y = 0; y < f.size.height; ++y)
        for (int x = 0; x < f.size.width; ++x) {
            if (f.instance[size_t(y) * f.size.pitch + x] != 0) continue;
            const double dist = glm::length(f.positionAt(x, y) - kContact);
            const float v = at(d, f, x, y, 3);
            if (dist < nearDist) st.minNear = std::min(st.minNear, v);
            if (dist > farDist) st.minFar = std::min(st.minFar, v);
        }
    return st;
}

// ---- sampling ----------------------------------------------------------------------------------

TEST(OcclusionSampling, HaltonRadicalInverses) {
    EXPECT_EQ(semshade_sequence(1, 0, 1), 0x80000000u);
    EXPECT_EQ(semshade_sequence(3, 0, 1), 0xc0000000u);
    EXPECT_EQ(semshade_sequence(6, 0, 1), 0x60000000u);
    EXPECT_EQ(semshade_sequence(1, 1, 1), uint32_t((1ull << 32) / 3));
    EXPECT_EQ(semshade_sequence(5, 1, 1), uint32_t((7ull << 32) / 9));   // 5 = 12₃ → 0.21₃ = 7/9
    EXPECT_EQ(semshade_sequence(7, 2, 1), uint32_t((11ull << 32) / 25)); // 7 = 12₅ → 0.21₅ = 11/25
    EXPECT_NE(semshade_sequence(7, 2, 0), semshade_sequence(7, 2, 1));
    // Frames continue the sequence: frame 1 starts where frame 0 ended.
    EXPECT_EQ(semshade_sequence_index(0, 16, 1), semshade_sequence_index(15, 16, 0) + 1);
    EXPECT_NE(semshade_pixel_rotation(3, 4, SEMSHADE_SALT_NEAR, 0),
              semshade_pixel_rotation(3, 4, SEMSHADE_SALT_FAR, 0));
}

/// Malley's method over Halton, hashed random and rotated points: E[cosθ] = 2/3,
/// E[cos²θ] = 1/2, E[x] = E[y] = 0 for the pdf cosθ/π. The table's angle-sum form is checked too.
TEST(OcclusionSampling, MalleyDirectionsAreCosineDistributed) {
    for (const bool halton : {true, false})
        for (const bool rotate : {false, true}) {
            SCOPED_TRACE(std::string(halton ? "halton" : "random") + (rotate ? " rotated" : ""));
            const uint32_t n = halton ? 4096 : 65536;
            const double tol = halton ? 2e-3 : 8e-3;
            const auto table = hemisphereSamples(n, 3, halton);
            const uint32_t r0 = rotate ? semshade_pixel_rotation(17, 5, SEMSHADE_SALT_NEAR, 0) : 0;
            const uint32_t r1 = rotate ? semshade_pixel_rotation(17, 5, SEMSHADE_SALT_NEAR, 1) : 0;
            const double a = 2 * M_PI * semshade_unit(r1);
            double cz = 0, cz2 = 0, mx = 0, my = 0, maxDiff = 0;
            for (uint32_t i = 0; i < n; ++i) {
                const uint32_t index = semshade_sequence_index(i, n, 3);
                float x, y, z;
                semshade_malley(semshade_unit(semshade_sequence(index, 0, halton) + r0),
                                semshade_unit(semshade_sequence(index, 1, halton) + r1), &x, &y, &z);
                cz += z;
                cz2 += double(z) * z;
                mx += x;
                my += y;
                const double rd = std::sqrt(double(semshade_unit(table[i].u0 + r0)));
                const double tx = rd * (table[i].cosPhi * std::cos(a) - table[i].sinPhi * std::sin(a));
                maxDiff = std::max(maxDiff, std::abs(tx - x));
                ASSERT_GT(z, 0.0f);
                ASSERT_NEAR(double(x) * x + double(y) * y + double(z) * z, 1.0, 1e-5);
            }
            EXPECT_NEAR(cz / n, 2.0 / 3.0, tol);
            EXPECT_NEAR(cz2 / n, 0.5, tol);
            EXPECT_NEAR(mx / n, 0.0, tol);
            EXPECT_NEAR(my / n, 0.0, tol);
            EXPECT_LT(maxDiff, 1e-5) << "table angle sums disagree with Malley's mapping";
        }
}

// ---- known answers ------------------------------------------------------------------------------

/// A plane facing the camera: nothing occludes, and the environment is the cosine-weighted
/// mean of lerp(ground, sky, (1 + ω_y)/2), i.e. lerp at 1/2 + n_y/3 for a tilted plane.
TEST(Occlusion, PlaneFacingCameraIsUnoccluded) {
    for (cl::Context* ctx : contexts()) {
        SCOPED_TRACE(lanesTrace(*ctx));
        for (const glm::dvec3 n : {glm::dvec3(0, 0, -1), glm::dvec3(0, 0.6, -0.8)}) {
            const HostFrame f = test::raycast(kW, kH, {plane({0, 0, 50}, n)});
            Settings s = sceneSettings();
            s.samples = 256;
            const DeviceResult d = runDevice(*ctx, f, s);
            checkAll(d, f, s);
            for (int y = 0; y < kH; ++y)
                for (int x = 0; x < kW; ++x) {
                    ASSERT_EQ(at(d, f, x, y, 3), 1.0f) << x << "," << y;
                    const double lerpA = 0.5 + f.normalAt(x, y).y / 3.0;
                    for (int c = 0; c < 3; ++c) {
                        const double want = s.ambientIntensity *
                                            (s.groundColor[c] + (s.skyColor[c] - s.groundColor[c]) * lerpA);
                        // 256 samples estimate the mean of ω_y: the error scales with sky − ground.
                        const double spread = s.ambientIntensity * std::abs(s.skyColor[c] - s.groundColor[c]);
                        ASSERT_NEAR(at(d, f, x, y, c), want, 1e-2 * spread + 1e-5)
                            << x << "," << y << " channel " << c;
                    }
                }
        }
    }
}

/// Sphere resting on a plane: matches the reference; darker near the contact, 1 far away.
TEST(Occlusion, SphereOnPlaneMatchesReference) {
    const HostFrame f = test::raycast(kW, kH, sphereOnPlane());
    for (cl::Context* ctx : contexts()) {
        SCOPED_TRACE(lanesTrace(*ctx));
        const Settings s = sceneSettings();
        const DeviceResult d = runDevice(*ctx, f, s);
        checkAll(d, f, s);
        const PlaneStats st = planeStats(d, f, 4.0, 8.0 + 3 * s.farRadius);
        EXPECT_LT(st.minNear, 0.7f) << "no occlusion at the contact";
        EXPECT_EQ(st.minFar, 1.0f) << "occlusion far from the sphere";
    }
}

TEST(Occlusion, SameRegionIgnoredDifferentRegionCounted) {
    const HostFrame same = test::raycast(kW, kH, sphereOnPlane(1, 1));
    const HostFrame other = test::raycast(kW, kH, sphereOnPlane(2, 2));
    for (cl::Context* ctx : contexts()) {
        SCOPED_TRACE(lanesTrace(*ctx));
        const Settings s = sceneSettings();
        const DeviceResult dSame = runDevice(*ctx, same, s), dOther = runDevice(*ctx, other, s);
        checkAll(dSame, same, s);
        for (int y = 0; y < kH; ++y)
            for (int x = 0; x < kW; ++x)
                ASSERT_EQ(at(dSame, same, x, y, 3), 1.0f) << "same region occludes at " << x << "," << y;
        EXPECT_LT(planeStats(dOther, other, 4.0, 1e9).minNear, 0.7f);
        // Plain SSDO (no region test) counts the same-region occluder.
        Options plain;
        plain.semantic = false;
        const DeviceResult dPlain = runDevice(*ctx, same, s, plain);
        checkAll(dPlain, same, s, plain);
        EXPECT_LT(planeStats(dPlain, same, 4.0, 1e9).minNear, 0.7f);
    }
}

TEST(Occlusion, CastsAndReceivesFlagsRespected) {
    auto prims = sphereOnPlane();
    prims[1].flags &= ~SEMSHADE_FLAG_CASTS_OCCLUSION;
    const HostFrame noCast = test::raycast(kW, kH, prims);
    prims = sphereOnPlane();
    prims[0].flags &= ~SEMSHADE_FLAG_RECEIVES_OCCLUSION;
    const HostFrame noReceive = test::raycast(kW, kH, prims);
    for (cl::Context* ctx : contexts()) {
        SCOPED_TRACE(lanesTrace(*ctx));
        const Settings s = sceneSettings();
        const DeviceResult a = runDevice(*ctx, noCast, s), b = runDevice(*ctx, noReceive, s);
        checkAll(a, noCast, s);
        checkAll(b, noReceive, s);
        EXPECT_EQ(planeStats(a, noCast, 1e9, -1).minNear, 1.0f)
            << "a sphere that casts no occlusion darkened the plane";
        EXPECT_EQ(planeStats(b, noReceive, 1e9, -1).minNear, 1.0f)
            << "a plane that receives no occlusion got darker";
    }
}

/// Levels k (sphere in another region: occludes) and k+1 (same region: does not).
TEST(Occlusion, LevelBlendAndKernelChoice) {
    const HostFrame f = test::raycast(kW, kH, sphereOnPlane(2, 1));
    for (cl::Context* ctx : contexts()) {
        SCOPED_TRACE(lanesTrace(*ctx));
        const Settings s = sceneSettings();
        auto run = [&](float t, int two, const char* kernel) {
            Options o;
            o.t = t;
            o.twoLevels = two;
            const DeviceResult d = runDevice(*ctx, f, s, o);
            EXPECT_EQ(d.launches.size(), 1u);
            if (!d.launches.empty()) {
                EXPECT_EQ(d.launches[0].kernel, kernel) << "t " << t;
                EXPECT_EQ(d.launches[0].pass, OcclusionPass::kName);
            }
            checkAll(d, f, s, o);
            return d;
        };
        const DeviceResult k0 = run(0.0f, -1, OcclusionPass::kOneLevelKernel);
        const DeviceResult k1 = run(1.0f, -1, OcclusionPass::kOneLevelKernel);
        const DeviceResult half = run(0.5f, -1, OcclusionPass::kTwoLevelKernel);
        const DeviceResult forced0 = run(0.0f, 1, OcclusionPass::kTwoLevelKernel);
        const DeviceResult forced1 = run(1.0f, 1, OcclusionPass::kTwoLevelKernel);
        EXPECT_LT(planeStats(k0, f, 4.0, 1e9).minNear, 0.7f);
        EXPECT_EQ(planeStats(k1, f, 1e9, -1).minNear, 1.0f);
        double worstHalf = 0, worstEnds = 0;
        for (int c = 0; c < 4; ++c)
            for (int y = 0; y < kH; ++y)
                for (int x = 0; x < kW; ++x) {
                    const double a = at(k0, f, x, y, c), b = at(k1, f, x, y, c);
                    worstHalf = std::max(worstHalf, std::abs(at(half, f, x, y, c) - 0.5 * (a + b)));
                    worstEnds = std::max({worstEnds, std::abs(at(forced0, f, x, y, c) - a),
                                          std::abs(at(forced1, f, x, y, c) - b)});
                }
        EXPECT_LT(worstHalf, 1e-6) << "t = 0.5 is not the mean of the two levels";
        EXPECT_EQ(worstEnds, 0.0) << "the two-level kernel at t = 0 / 1 differs from one level";
    }
}

/// Toggles and progressive refinement, orthographic view: all against the reference.
TEST(Occlusion, SamplingTogglesAndOrthographicMatchReference) {
    const HostFrame persp = test::raycast(kW, kH, sphereOnPlane());
    const HostFrame ortho = test::raycast(kW, kH, sphereOnPlane(), 40.0, 50.0);
    for (cl::Context* ctx : contexts()) {
        SCOPED_TRACE(lanesTrace(*ctx));
        for (const HostFrame* f : {&persp, &ortho})
            for (int variant = 0; variant < 4; ++variant) {
                SCOPED_TRACE("variant " + std::to_string(variant));
                Settings s = sceneSettings();
                s.halton = variant != 1;
                s.pixelRotation = variant != 2;
                Options o;
                o.frameIndex = variant == 3 ? 7 : 0;
                checkAll(runDevice(*ctx, *f, s, o), *f, s, o);
            }
    }
}

TEST(Occlusion, ZeroAndOneSample) {
    const HostFrame f = test::raycast(kW, kH, sphereOnPlane());
    for (cl::Context* ctx : contexts()) {
        SCOPED_TRACE(lanesTrace(*ctx));
        Settings s = sceneSettings();
        s.samples = 0;
        const DeviceResult d0 = runDevice(*ctx, f, s);
        checkAll(d0, f, s); // the reference: V = 1 and the analytic environment
        for (int y = 0; y < kH; ++y)
            for (int x = 0; x < kW; ++x)
                ASSERT_EQ(at(d0, f, x, y, 3), 1.0f);
        s.samples = 1;
        checkAll(runDevice(*ctx, f, s), f, s);
    }
}

/// Grazing views, off-screen samples, geometry at the near plane, the camera inside geometry,
/// extreme radii, a 1×1 image, flushed denormals: finite, in range, and the reference wherever it is
/// decidable.
TEST(Occlusion, HardCases) {
    struct Case {
        std::string name;
        int w, h;
        std::vector<Primitive> prims;
        float nearR, farR;
        std::string options;
    };
    const std::vector<Case> cases = {
        {"grazing floor", kW, kH, {plane({0, -2, 40}, {0, 1, -0.01}), sphere({3, -1, 40}, 1.0)}, 3, 12, ""},
        {"off-screen samples", kW, kH, {plane({0, 0, 30}, {0, 0, -1}), sphere({9.5, 0, 25}, 3.0)}, 3, 40, ""},
        {"near plane", kW, kH, {plane({0, 0, 0.11}, {0.1, 0, -1}), sphere({0, 0, 0.5}, 1.0)}, 3, 60, ""},
        {"camera inside a sphere", kW, kH, {}, 3, 12, ""},
        {"tiny radii", kW, kH, sphereOnPlane(), 0.01f, 0.01f, ""},
        {"huge radii", kW, kH, sphereOnPlane(), 1e5f, 1e5f, ""},
        {"1x1 image", 1, 1, sphereOnPlane(), 3, 12, ""},
        {"denormals flushed", kW, kH, sphereOnPlane(), 3, 12, "-cl-denorms-are-zero"},
        {"denormals flushed, tiny", kW, kH, sphereOnPlane(), 0.01f, 0.01f, "-cl-denorms-are-zero"},
    };
    for (cl::Context* ctx : contexts())
        for (const Case& c : cases) {
            SCOPED_TRACE(lanesTrace(*ctx) + ", " + c.name);
            const HostFrame f = c.name == "camera inside a sphere" ? insideSphere(c.w, c.h, 20.0)
                                                                   : test::raycast(c.w, c.h, c.prims);
            Settings s = sceneSettings();
            s.nearRadius = c.nearR;
            s.farRadius = c.farR;
            if (c.name == "tiny radii" || c.name == "denormals flushed, tiny") s.occlusionBias = 0.001f;
            Options o;
            o.buildOptions = c.options;
            const DeviceResult d = runDevice(*ctx, f, s, o);
            checkAll(d, f, s, o);
            if (c.name == "camera inside a sphere") { // the concave seam between the two regions
                EXPECT_LT(*std::min_element(d.out.begin() + 3 * f.size.plane(), d.out.end()), 1.0f);
            }
        }
}

} // namespace
} // namespace semshade
