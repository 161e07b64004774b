// The G-buffer against an independent double-precision ray–sphere reference, at every pixel.
// The reference shares no code with kernels/gbuffer.cl: it builds world-space spheres from the
// scene itself, moves them to view space with Camera::toView, traces the pixel-centre rays the
// kernel documents, and bins spheres by their projected bounding cubes, not the kernel's tangent
// rectangles. Pixels that float arithmetic cannot decide (a ray within kBand·(|centre| + r) of
// tangency, two nearest depths within kBand relative, a hit at the near plane) are excluded and
// counted, and must be a small fraction; every other pixel must match: depth, position and
// normal within a tolerance that follows the conditioning of the hit, ids and albedo exactly,
// background fully cleared, no NaN anywhere (padding included).
#include "TestDevice.hpp"
#include "passes/GBufferPass.hpp"
#include "scene/ProceduralMolecule.hpp"
#include "scene/SceneSource.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <gtest/gtest.h>
#include <limits>
#include <map>
#include <random>
#include <sstream>

namespace semshade {
namespace {

constexpr uint32_t kBackground = 0xffffffffu;
constexpr double kInf = std::numeric_limits<double>::infinity();
/// Relative width of the band where float cannot decide hit/miss or which sphere is nearer:
/// about 30 float ulps. The kernel stayed exact down to 1e-7 here; the margin leaves room for
/// devices with looser sqrt and division (OpenCL allows 3 ulp), and the textbook b² − ac form
/// fails far outside it (errors of 1e-3 relative at 3000 Å).
constexpr double kBand = 2e-6;

struct RefSphere {
    glm::dvec3 c; ///< view space
    double r;
    uint32_t instance, atom, albedo;
};

/// Every atom's sphere in view space. Spheres identical in double (the same atom of two
/// instances placed identically) are kept once, under the smaller index: the kernel computes
/// them bit-identically, so they tie exactly and the tie rule keeps the smaller index.
/// With `lod`, each instance's spheres are those of coarse level `lodLevel` of its template (or
/// its coarsest), each reporting its representative atom and its cluster colour.
std::vector<RefSphere> viewSpheres(const Scene& scene, const Camera& cam,
                                   const std::vector<TemplateLod>* lod = nullptr, int lodLevel = 0) {
    std::vector<RefSphere> out;
    std::map<std::array<double, 4>, bool> seen;
    for (size_t i = 0; i < scene.instances.size(); ++i) {
        const Instance& inst = scene.instances[i];
        const MoleculeTemplate& t = scene.templates[inst.templateIndex];
        const std::vector<glm::vec4>* spheres = &t.atoms;
        const std::vector<PackedColor>* colors = &t.colors;
        const std::vector<uint32_t>* atomOf = nullptr;
        if (lod && lodLevel > 0) {
            const auto& levels = (*lod)[inst.templateIndex].levels;
            if (!levels.empty()) {
                const LodLevel& L = levels[std::min<size_t>(size_t(lodLevel), levels.size()) - 1];
                spheres = &L.spheres;
                colors = &L.colors;
                atomOf = &L.atom;
            }
        }
        for (size_t a = 0; a < spheres->size(); ++a) {
            const glm::vec4& sp = (*spheres)[a];
            const glm::dvec3 world = inst.position + inst.rotation * glm::dvec3(sp);
            const RefSphere s{cam.toView(world), double(sp.w), uint32_t(i),
                              atomOf ? (*atomOf)[a] : uint32_t(a),
                              (inst.color >> 24) != 0 ? inst.color : (*colors)[a]};
            if (seen.emplace(std::array<double, 4>{s.c.x, s.c.y, s.c.z, s.r}, true).second) out.push_back(s);
        }
    }
    return out;
}

struct Ray {
    glm::dvec3 o, d; ///< d.z == 1, so the ray parameter is the view depth
};

Ray pixelRay(const Camera& cam, int W, int H, int x, int y) {
    const double s = cam.orthographic ? cam.orthoHalfHeight : cam.tanHalfFovY;
    const double u = ((x + 0.5) * 2.0 / W - 1.0) * s * cam.aspect;
    const double v = (1.0 - (y + 0.5) * 2.0 / H) * s;
    if (cam.orthographic) return {{u, v, 0.0}, {0.0, 0.0, 1.0}};
    return {{0.0, 0.0, 0.0}, {u, v, 1.0}};
}

struct SphereHit {
    bool hit = false, far = false;
    double z = kInf;
    double ambiguousZ = kInf; ///< nearest depth an undecidable outcome could produce
    /// Depth change per relative perturbation of the inputs: grows as 1/√margin towards the
    /// silhouette, where a float kernel's depth is legitimately less precise.
    double sensitivity = 0.0;
};

SphereHit intersect(const Ray& ray, const RefSphere& s, double nearClip) {
    SphereHit h;
    const double len = glm::length(ray.d);
    const glm::dvec3 dir = ray.d / len;
    const glm::dvec3 oc = s.c - ray.o;
    const double along = glm::dot(oc, dir);
    const double miss = glm::length(oc - along * dir); // closest approach of ray and centre
    const double tol = kBand * (glm::length(s.c) + s.r);
    if (std::abs(miss - s.r) < tol) h.ambiguousZ = along / len;
    if (miss > s.r) return h;
    const double half = std::sqrt((s.r - miss) * (s.r + miss));
    const double zn = (along - half) / len, zf = (along + half) / len;
    h.sensitivity = (glm::length(s.c) + s.r) * (1.0 + miss / std::max(half, 1e-30 * s.r)) / len;
    if (std::abs(zn - nearClip) < tol || std::abs(zf - nearClip) < tol) h.ambiguousZ = nearClip;
    if (zn >= nearClip) {
        h.hit = true;
        h.z = zn;
    } else if (zf >= nearClip) {
        h.hit = h.far = true;
        h.z = zf;
    }
    return h;
}

struct RefPixel {
    int sphere = -1; ///< index into the sphere list, -1 background
    bool far = false, ambiguous = false;
    double z = kInf, second = kInf, ambiguousZ = kInf, sensitivity = 0.0;
};

/// Conservative pixel rectangle [x0, x1] × [y0, y1] of a sphere: the projection of its
/// bounding cube, padded two pixels. Empty when x0 > x1.
std::array<int, 4> refRect(const Camera& cam, int W, int H, const RefSphere& s) {
    if (s.c.z + s.r < cam.nearClip) return {1, 1, 0, 0};
    const double sy = cam.orthographic ? cam.orthoHalfHeight : cam.tanHalfFovY, sx = sy * cam.aspect;
    if (!cam.orthographic && s.c.z - s.r <= 1e-9) return {0, 0, W - 1, H - 1};
    double lo[2] = {kInf, kInf}, hi[2] = {-kInf, -kInf};
    for (int k = 0; k < 8; ++k) {
        const glm::dvec3 p = s.c + s.r * glm::dvec3(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1);
        const double u = cam.orthographic ? p.x : p.x / p.z, v = cam.orthographic ? p.y : p.y / p.z;
        const double px = (u / sx + 1.0) * 0.5 * W - 0.5, py = (1.0 - v / sy) * 0.5 * H - 0.5;
        lo[0] = std::min(lo[0], px), hi[0] = std::max(hi[0], px);
        lo[1] = std::min(lo[1], py), hi[1] = std::max(hi[1], py);
    }
    const double x0 = std::max(std::floor(lo[0]) - 2, 0.0), x1 = std::min(std::ceil(hi[0]) + 2, W - 1.0);
    const double y0 = std::max(std::floor(lo[1]) - 2, 0.0), y1 = std::min(std::ceil(hi[1]) + 2, H - 1.0);
    if (x0 > x1 || y0 > y1) return {1, 1, 0, 0};
    return {int(x0), int(y0), int(x1), int(y1)};
}

std::vector<RefPixel> referenceImage(const std::vector<RefSphere>& spheres, const Camera& cam, int W, int H) {
    std::vector<RefPixel> img(size_t(W) * H);
    for (size_t i = 0; i < spheres.size(); ++i) {
        const auto rc = refRect(cam, W, H, spheres[i]);
        for (int y = rc[1]; y <= rc[3]; ++y)
            for (int x = rc[0]; x <= rc[2]; ++x) {
                const SphereHit h = intersect(pixelRay(cam, W, H, x, y), spheres[i], cam.nearClip);
                RefPixel& p = img[size_t(y) * W + x];
                p.ambiguousZ = std::min(p.ambiguousZ, h.ambiguousZ);
                if (!h.hit) continue;
                if (h.z < p.z) { // spheres arrive in index order: equal depths keep the first
                    p.second = p.z;
                    p.z = h.z;
                    p.sphere = int(i);
                    p.sensitivity = h.sensitivity;
                    p.far = h.far;
                } else {
                    p.second = std::min(p.second, h.z);
                }
            }
    }
    for (RefPixel& p : img) {
        const bool undecided = p.ambiguousZ < kInf && p.ambiguousZ <= p.z + kBand * std::abs(p.ambiguousZ);
        const bool tie = p.second < kInf && p.second - p.z <= kBand * std::abs(p.second);
        p.ambiguous = undecided || tie;
    }
    return img;
}

/// One frame read back from the device, unpadded, plus whether the padded buffers hold a NaN.
struct Frame {
    int W = 0, H = 0;
    std::vector<float> depth, position, normal; // position/normal interleaved xyz
    std::vector<uint32_t> ids, albedo;          // ids interleaved (instance, atom)
    size_t nanCount = 0;
};

/// The pass under test with its output buffers, on the test device.
struct Rig {
    explicit Rig(const Scene& scene, cl::Context& context = test::device()) : ctx(context), pass(context) {
        pass.setScene(scene);
    }
    GBufferStats render(const Camera& cam, int W, int H) {
        const GBufferStats st = pass.render(cam, FrameSize::of(W, H), out);
        ctx.finish();
        return st;
    }
    cl::Context& ctx;
    GBufferPass pass;
    GBuffer out;
};

Frame readFrame(Rig& r) {
    cl::Context& ctx = r.ctx;
    const FrameSize& s = r.out.size;
    const size_t plane = s.plane();
    Frame f;
    f.W = s.width;
    f.H = s.height;
    const auto pos = ctx.read<float>(r.out.position, 3 * plane),
               nrm = ctx.read<float>(r.out.normal, 3 * plane);
    const auto depth = ctx.read<float>(r.out.depth, plane);
    const auto inst = ctx.read<uint32_t>(r.out.instanceId, plane),
               atom = ctx.read<uint32_t>(r.out.atomId, plane);
    const auto albedo = ctx.read<uint32_t>(r.out.albedo, plane);
    for (int y = 0; y < f.H; ++y)
        for (int x = 0; x < f.W; ++x) {
            const size_t o = size_t(y) * s.pitch + x;
            f.depth.push_back(depth[o]);
            for (int c = 0; c < 3; ++c) {
                f.position.push_back(pos[c * plane + o]);
                f.normal.push_back(nrm[c * plane + o]);
            }
            f.ids.push_back(inst[o]);
            f.ids.push_back(atom[o]);
            f.albedo.push_back(albedo[o]);
        }
    // The padding is written too (later passes read whole tiles): no NaN anywhere.
    for (const auto* v : {&pos, &nrm, &depth})
        for (float x : *v)
            f.nanCount += std::isnan(x) ? 1 : 0;
    return f;
}

/// Errors allowed at a hit pixel: an absolute floor plus the error a relative perturbation of
/// `relative` in the kernel's float inputs (centre, radius, ray) causes at that pixel, so the
/// bound is tight in a sphere's interior and loosens only towards its silhouette.
struct Tolerance {
    double depthAbs = 1e-4; ///< Å
    double normalAbs = 1e-4;
    double relative = 1e-6;              ///< ~16 float ulps
    double maxAmbiguousFraction = 0.002; ///< of all pixels
    size_t maxMismatches = 0;
};

struct Report {
    size_t pixels = 0, hits = 0, ambiguous = 0, mismatches = 0;
    double maxDepthError = 0.0, maxNormalError = 0.0, maxPositionError = 0.0;
    double worstRatio = 0.0; ///< largest error / tolerance of a pixel with the right ids
    std::string worst;       ///< the worst mismatching pixels, OIDN compareImage style
};

std::string describe(const RefPixel& e, const std::vector<RefSphere>& s, const Camera& cam, int W, int H,
                     int x, int y) {
    std::ostringstream os;
    os.precision(9);
    if (e.sphere < 0) return "background";
    const RefSphere& sp = s[size_t(e.sphere)];
    const Ray ray = pixelRay(cam, W, H, x, y);
    const glm::dvec3 p = ray.o + e.z * ray.d, n = (e.far ? sp.c - p : p - sp.c) / sp.r;
    os << "inst " << sp.instance << " atom " << sp.atom << " depth " << e.z << " n (" << n.x << ", " << n.y
       << ", " << n.z << ")" << (e.far ? " far root" : "");
    return os.str();
}

/// Compares the pass's last frame with the reference for `scene` seen by `cam` (at coarse level
/// `lodLevel` of `lod` when given).
Report compareWithReference(Rig& r, const Scene& scene, const Camera& cam, const Tolerance& tol = {},
                            const std::vector<TemplateLod>* lod = nullptr, int lodLevel = 0) {
    const Frame f = readFrame(r);
    const int W = f.W, H = f.H;
    const auto spheres = viewSpheres(scene, cam, lod, lodLevel);
    const auto ref = referenceImage(spheres, cam, W, H);
    Report rep;
    rep.pixels = size_t(W) * H;
    std::vector<std::pair<double, std::string>> bad; // (badness, text)
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const size_t i = size_t(y) * W + x;
            const RefPixel& e = ref[i];
            if (e.ambiguous) {
                rep.ambiguous++;
                continue;
            }
            const uint32_t inst = f.ids[2 * i], atom = f.ids[2 * i + 1];
            const float* gp = &f.position[3 * i];
            const float* gn = &f.normal[3 * i];
            double badness = 0.0;
            if (e.sphere < 0) {
                const bool clean = inst == kBackground && atom == kBackground && f.depth[i] == 0.0f &&
                                   f.albedo[i] == 0u && gp[0] == 0 && gp[1] == 0 && gp[2] == 0 &&
                                   gn[0] == 0 && gn[1] == 0 && gn[2] == 0;
                if (!clean) badness = kInf;
            } else {
                rep.hits++;
                const RefSphere& s = spheres[size_t(e.sphere)];
                const Ray ray = pixelRay(cam, W, H, x, y);
                const glm::dvec3 p = ray.o + e.z * ray.d, n = (e.far ? s.c - p : p - s.c) / s.r;
                const double dErr = std::abs(double(f.depth[i]) - e.z);
                const double pErr = glm::length(glm::dvec3(gp[0], gp[1], gp[2]) - p);
                const glm::dvec3 nd = glm::abs(glm::dvec3(gn[0], gn[1], gn[2]) - n);
                const double nErr = std::max({nd.x, nd.y, nd.z});
                const double dTol = tol.depthAbs + tol.relative * e.sensitivity;
                const double pTol = dTol * glm::length(ray.d), nTol = tol.normalAbs + pTol / s.r;
                if (inst != s.instance || atom != s.atom || f.albedo[i] != s.albedo || !(nErr == nErr))
                    badness = kInf;
                else
                    badness = std::max({dErr / dTol, pErr / pTol, nErr / nTol});
                if (badness != kInf) {
                    rep.worstRatio = std::max(rep.worstRatio, badness);
                    rep.maxDepthError = std::max(rep.maxDepthError, dErr);
                    rep.maxPositionError = std::max(rep.maxPositionError, pErr);
                    rep.maxNormalError = std::max(rep.maxNormalError, nErr);
                }
            }
            if (!(badness <= 1.0)) {
                rep.mismatches++;
                std::ostringstream os;
                os.precision(9);
                os << "  (" << x << ", " << y << ") expected " << describe(e, spheres, cam, W, H, x, y)
                   << "\n           got inst " << inst << " atom " << atom << " depth " << f.depth[i]
                   << " n (" << gn[0] << ", " << gn[1] << ", " << gn[2] << ") albedo " << std::hex
                   << f.albedo[i];
                bad.emplace_back(std::isnan(badness) ? kInf : badness, os.str());
            }
        }
    std::stable_sort(bad.begin(), bad.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    for (size_t k = 0; k < std::min<size_t>(bad.size(), 8); ++k)
        rep.worst += bad[k].second + "\n";
    if (f.nanCount) rep.worst += "  " + std::to_string(f.nanCount) + " NaN values in the padded buffers\n";
    rep.mismatches += f.nanCount;
    return rep;
}

std::string summary(const Report& r) {
    std::ostringstream os;
    os << r.pixels << " px, " << r.hits << " hits, " << r.ambiguous << " ambiguous, " << r.mismatches
       << " mismatches; max error depth " << r.maxDepthError << " Å, position " << r.maxPositionError
       << " Å, normal " << r.maxNormalError << "; worst error/tolerance " << r.worstRatio << "\n"
       << r.worst;
    return os.str();
}

/// Renders and compares; returns the report so cases can add their own checks.
Report renderAndCompare(Rig& r, const Scene& scene, const Camera& cam, int W, int H,
                        const Tolerance& tol = {}) {
    r.render(cam, W, H);
    const Report rep = compareWithReference(r, scene, cam, tol);
    EXPECT_LE(rep.mismatches, tol.maxMismatches) << summary(rep);
    EXPECT_LE(double(rep.ambiguous), tol.maxAmbiguousFraction * double(rep.pixels)) << summary(rep);
    return rep;
}

/// A scene of one template holding `atoms` (local xyz, radius w), placed at each position.
Scene atomsScene(const std::vector<glm::vec4>& atoms, const std::vector<glm::dvec3>& positions) {
    Scene s;
    s.name = "test";
    const int node = s.addNode("all");
    MoleculeTemplate t;
    t.name = "atoms";
    t.atoms = atoms;
    for (size_t a = 0; a < atoms.size(); ++a)
        t.colors.push_back(packColor(uint8_t(a * 37), uint8_t(a * 91), 7));
    s.templates.push_back(t);
    for (const auto& p : positions) {
        Instance inst;
        inst.node = uint32_t(node);
        inst.position = p;
        s.instances.push_back(inst);
    }
    s.finalize();
    return s;
}

Camera cameraFor(const Scene& scene, int W, int H, glm::dvec3 viewDir = {0, 0, -1}, glm::dvec3 up = {0, 1, 0},
                 double orthoHeight = 0.0) {
    CameraSpec spec;
    spec.viewDir = viewDir;
    spec.up = up;
    if (orthoHeight > 0.0) spec.orthoHeight = orthoHeight;
    return makeCamera(scene, spec, W, H);
}

TEST(GBufferTest, SingleSpherePerspectiveAndOrthographic) {
    const Scene scene = makeSphereScene(glm::dvec3(3.0, -2.0, 1.0), 10.0);
    Rig r(scene);
    const int W = 97, H = 61; // odd: the centre pixel's ray is the optical axis
    for (double ortho : {0.0, 30.0}) {
        const Camera cam = cameraFor(scene, W, H, {0, 0, -1}, {0, 1, 0}, ortho);
        const Report rep = renderAndCompare(r, scene, cam, W, H);
        EXPECT_GT(rep.hits, rep.pixels / 10);
        // Known answer: the axis ray meets the sphere at distance − radius.
        EXPECT_NEAR(readFrame(r).depth[size_t(H / 2) * W + W / 2], cam.distance - 10.0, 1e-4)
            << "ortho " << ortho;
    }
}

TEST(GBufferTest, SpheresSceneFromSeveralViews) {
    const Scene scene = makeSpheresScene(3000, 7);
    Rig r(scene);
    const int W = 250, H = 150; // partial tiles at the right and bottom
    const std::vector<std::pair<glm::dvec3, glm::dvec3>> views = {
        {{0, 0, -1}, {0, 1, 0}}, {{1, 0, 0}, {0, 1, 0}}, {{0, -1, 0}, {0, 0, 1}}, {{1, 1, 1}, {0, 1, 0}}};
    for (const auto& [dir, up] : views)
        for (double ortho : {0.0, 2.2 * scene.bounds().radius()}) {
            SCOPED_TRACE("view (" + std::to_string(dir.x) + ", " + std::to_string(dir.y) + ", " +
                         std::to_string(dir.z) + ") ortho " + std::to_string(ortho));
            const Camera cam = cameraFor(scene, W, H, dir, up, ortho);
            const Report rep = renderAndCompare(r, scene, cam, W, H);
            EXPECT_GT(rep.hits, rep.pixels / 20);
        }
}

TEST(GBufferTest, OverlappingSpheresPickTheNearest) {
    // Interpenetrating spheres of different sizes, and an exact duplicate instance: identical
    // spheres tie exactly and the smaller instance index must win everywhere.
    const std::vector<glm::vec4> atoms = {
        {0, 0, 0, 4}, {3, 0, 1, 3}, {-2, 1, 2, 2.5f}, {0.5f, -1, -3, 1.5f}, {0, 0, 4.5f, 1}};
    const Scene scene = atomsScene(atoms, {{0, 0, 0}, {0, 0, 0}, {1.5, 0.5, -0.5}});
    Rig r(scene);
    for (auto dir : {glm::dvec3(0, 0, -1), glm::dvec3(0, 0, 1), glm::dvec3(1, -0.5, 0.3)}) {
        const Camera cam = cameraFor(scene, 96, 80, dir);
        const Report rep = renderAndCompare(r, scene, cam, 96, 80);
        EXPECT_GT(rep.hits, rep.pixels / 4);
        const Frame f = readFrame(r);
        for (size_t i = 0; i < f.depth.size(); ++i)
            EXPECT_NE(f.ids[2 * i], 1u) << "duplicate won a tie";
    }
}

TEST(GBufferTest, CameraInsideASphereSeesItsInnerSurface) {
    // A 10 Å sphere about the origin holding two small ones, off the axis: one ahead of the
    // camera, one behind it. Inside, the near root is behind the eye and the far root is seen.
    const Scene scene = atomsScene({{0, 0, 0, 10}, {4, 2, -5, 1.5f}, {-3, -2, 5, 1}}, {{5.0, 6.0, 7.0}});
    Rig r(scene);
    const int W = 97, H = 61;
    for (double ortho : {0.0, 10.0}) // 10 Å high: every ray of the frame meets the sphere
        for (double distance : {0.0, 3.0}) {
            SCOPED_TRACE("ortho " + std::to_string(ortho) + " distance " + std::to_string(distance));
            CameraSpec spec;
            spec.distance = distance;
            spec.fovYDegrees = 90.0;
            if (ortho > 0.0) spec.orthoHeight = ortho;
            const Camera cam = makeCamera(scene, spec, W, H);
            const Report rep = renderAndCompare(r, scene, cam, W, H);
            EXPECT_EQ(rep.hits + rep.ambiguous, rep.pixels) << "every ray leaves through the sphere";
            const Frame f = readFrame(r);
            EXPECT_NEAR(f.depth[size_t(H / 2) * W + W / 2], 10.0 + distance, 1e-4);
            std::map<uint32_t, int> seen;
            for (int y = 0; y < H; ++y)
                for (int x = 0; x < W; ++x) {
                    const size_t i = size_t(y) * W + x;
                    seen[f.ids[2 * i + 1]]++;
                    const glm::dvec3 n(f.normal[3 * i], f.normal[3 * i + 1], f.normal[3 * i + 2]);
                    ASSERT_LT(glm::dot(n, pixelRay(cam, W, H, x, y).d), 0.0)
                        << "normal must face the viewer at (" << x << ", " << y << ")";
                }
            EXPECT_GT(seen[1], 0) << "the small sphere ahead is hidden";
            EXPECT_EQ(seen.count(2), 0u) << "the small sphere behind the camera was drawn";
        }
}

TEST(GBufferTest, SpheresBehindTheCameraAndAtTheNearPlane) {
    // Camera at the origin looking down −z (view z = −world z). Spheres behind it, one crossing
    // the near plane off-axis (its far root is seen), and some ahead.
    const std::vector<glm::vec4> atoms = {{0, 0, 20, 5},   {3, 2, 8, 4},    {0.25f, 0, -0.1f, 0.2f},
                                          {-2, 1, -12, 3}, {1, -1, -20, 4}, {0, 0, 0.3f, 0.1f}};
    const Scene scene = atomsScene(atoms, {{0, 0, 0}});
    Rig r(scene);
    CameraSpec spec;
    spec.fovYDegrees = 90.0;
    Camera cam = makeCamera(scene, spec, 120, 90);
    cam.position = glm::dvec3(0.0);
    EXPECT_EQ(r.render(cam, 120, 90).visibleInstances, 1u);
    const Report rep = compareWithReference(r, scene, cam);
    EXPECT_EQ(rep.mismatches, 0u) << summary(rep);
    const Frame f = readFrame(r);
    std::map<uint32_t, int> seen;
    for (size_t i = 0; i < f.depth.size(); ++i)
        seen[f.ids[2 * i + 1]]++;
    EXPECT_EQ(seen.count(0) + seen.count(1), 0u) << "spheres behind the camera were drawn";
    EXPECT_GT(seen[2], 0) << "the sphere cut by the near plane should show its inner surface";
    EXPECT_GT(seen[3] + seen[4], 0);

    // Everything behind the camera: an all-background frame, nothing visible.
    cam.position = glm::dvec3(1000.0, 0.0, 0.0);
    cam.forward = glm::dvec3(1.0, 0.0, 0.0);
    cam.right = glm::dvec3(0.0, 0.0, 1.0); // forward × up, up stays +y
    EXPECT_EQ(r.render(cam, 40, 30).visibleInstances, 0u);
    const Report empty = compareWithReference(r, scene, cam);
    EXPECT_EQ(empty.mismatches, 0u) << summary(empty);
    EXPECT_EQ(empty.hits, 0u);
}

TEST(GBufferTest, SceneFarFromTheOriginKeepsDepthPrecise) {
    Scene scene = makeSpheresScene(3000, 3);
    for (auto& inst : scene.instances)
        inst.position += glm::dvec3(1e5, -1e5, 1e5);
    scene.finalize();
    Rig r(scene);
    for (double ortho : {0.0, 2.2 * scene.bounds().radius()}) {
        const Camera cam = cameraFor(scene, 200, 128, {1, 0.5, -1}, {0, 1, 0}, ortho);
        const Report rep = renderAndCompare(r, scene, cam, 200, 128);
        EXPECT_LT(rep.maxDepthError, 0.01) << summary(rep);
        EXPECT_GT(rep.hits, rep.pixels / 10);
    }
}

TEST(GBufferTest, TinyAndOddImageSizes) {
    const Scene scene = makeSpheresScene(2000, 5);
    Rig r(scene);
    // Sizes change pitch and padding between frames: buffers are reallocated or reused.
    for (auto [W, H] : {std::pair{1, 1}, {97, 61}, {17, 1}, {1, 33}, {33, 17}, {1, 1}})
        for (double ortho : {0.0, 2.0 * scene.bounds().radius()}) {
            SCOPED_TRACE(std::to_string(W) + "x" + std::to_string(H) + " ortho " + std::to_string(ortho));
            const Camera cam = cameraFor(scene, W, H, {0.2, -0.3, -1}, {0, 1, 0}, ortho);
            // One pixel may well be ambiguous on its own: allow it, the others must match.
            Tolerance tol;
            tol.maxAmbiguousFraction = W * H < 200 ? 1.0 : 0.01;
            renderAndCompare(r, scene, cam, W, H, tol);
        }
}

std::vector<std::vector<uint8_t>> rawBuffers(Rig& r) {
    std::vector<std::vector<uint8_t>> out;
    const GBuffer& g = r.out;
    for (const cl::Buffer* b : {&g.position, &g.normal, &g.depth, &g.instanceId, &g.atomId, &g.albedo})
        out.push_back(r.ctx.read<uint8_t>(*b, b->bytes));
    return out;
}

TEST(GBufferTest, RendersAreBitIdentical) {
    const Scene scene = makeSpheresScene(20000, 11);
    Rig r(scene);
    const Camera a = cameraFor(scene, 160, 112, {0.3, 0.2, -1});
    const Camera b = cameraFor(scene, 160, 112, {-1, 0, 0.4});
    r.render(a, 160, 112);
    const auto first = rawBuffers(r);
    r.render(a, 160, 112);
    EXPECT_TRUE(first == rawBuffers(r)) << "two renders of one view differ";
    r.render(b, 160, 112);
    EXPECT_FALSE(first == rawBuffers(r)) << "a different view rendered the same frame";
    r.render(a, 160, 112);
    EXPECT_TRUE(first == rawBuffers(r)) << "rendering another view in between changed the frame";
}

TEST(GBufferTest, FrustumCullingSkipsInstancesOutsideTheView) {
    Scene scene = makeSpheresScene(3000, 2);
    const size_t inView = scene.instances.size();
    const Camera cam = cameraFor(scene, 128, 96); // frames every instance of the cluster
    Instance far = scene.instances[0];
    far.position = cam.target + 5000.0 * cam.right; // far to the side
    scene.instances.push_back(far);
    Instance behind = scene.instances[0];
    behind.position = cam.position - 200.0 * cam.forward; // behind the camera
    scene.instances.push_back(behind);
    Instance beyond = scene.instances[0];
    beyond.position = cam.target + 3.0 * cam.distance * cam.up + 2.0 * cam.distance * cam.forward; // above
    scene.instances.push_back(beyond);
    scene.finalize();
    Rig r(scene);
    const GBufferStats stats = r.render(cam, 128, 96);
    EXPECT_EQ(stats.visibleInstances, inView);
    EXPECT_EQ(stats.visibleAtoms, makeSpheresScene(3000, 2).atomCount());
    const Report rep = compareWithReference(r, scene, cam);
    EXPECT_EQ(rep.mismatches, 0u) << summary(rep);
}

TEST(GBufferTest, DenseGrazingSceneNeedsTheStableDiscriminant) {
    // Thousands of 1 Å spheres seen from 3 km away through a narrow field: every sphere is a
    // couple of pixels wide, so most covered pixels are near a silhouette, and b² − ac loses
    // all its digits there (b² ≈ 1e7 against r² = 1). The stable form must get them all.
    std::mt19937 rng(4);
    std::uniform_real_distribution<float> box(-60.0f, 60.0f);
    std::vector<glm::vec4> atoms;
    for (int i = 0; i < 6000; ++i)
        atoms.push_back({box(rng), 0.6f * box(rng), box(rng), 1.0f});
    const Scene scene = atomsScene(atoms, {{10.0, 20.0, -30.0}});
    Rig r(scene);
    CameraSpec spec;
    spec.distance = 3000.0;
    spec.fovYDegrees = 2.0;
    spec.viewDir = {0.1, -0.2, -1.0};
    const int W = 200, H = 120;
    // Silhouettes everywhere: about half a percent of pixels fall in the undecidable band.
    Tolerance tol;
    tol.maxAmbiguousFraction = 0.01;
    const Camera cam = makeCamera(scene, spec, W, H);
    const Report rep = renderAndCompare(r, scene, cam, W, H, tol);
    EXPECT_GT(rep.hits, rep.pixels / 3);
    EXPECT_GT(rep.ambiguous, 0u) << "the scene should graze";
    // Orthographic rays graze the same way.
    spec.orthoHeight = 110.0;
    const Camera ortho = makeCamera(scene, spec, W, H);
    renderAndCompare(r, scene, ortho, W, H, tol);
}

TEST(GBufferTest, ScalarLanesMatchTheReferenceToo) {
    // The kernels compiled one pixel per work-item (the GPU layout) on the same device: the
    // per-pixel rectangle test, one-row work-items and scalar stores all get exercised.
    cl::Context scalar(test::device().device(), cl::SourceSet(), 1);
    ASSERT_EQ(scalar.lanes(), 1);
    const Scene spheres = makeSpheresScene(3000, 9);
    Rig r(spheres, scalar);
    for (double ortho : {0.0, 2.2 * spheres.bounds().radius()}) {
        SCOPED_TRACE("ortho " + std::to_string(ortho));
        const Camera cam = cameraFor(spheres, 97, 61, {0.4, -0.2, -1}, {0, 1, 0}, ortho);
        const Report rep = renderAndCompare(r, spheres, cam, 97, 61);
        EXPECT_GT(rep.hits, rep.pixels / 20);
    }
    // Camera inside a sphere holding 40 small ones: one template of three chunks (16+16+9).
    std::vector<glm::vec4> atoms = {{0, 0, 0, 10}};
    for (int i = 0; i < 40; ++i)
        atoms.push_back({float(i % 5) - 2.0f, float(i / 5 % 4) - 1.5f, -4.0f - i / 20, 0.4f});
    const Scene inside = atomsScene(atoms, {{1.0, 2.0, 3.0}});
    Rig ri(inside, scalar);
    CameraSpec spec;
    spec.distance = 3.0;
    spec.fovYDegrees = 90.0;
    const Camera cam = makeCamera(inside, spec, 40, 24);
    const Report rep = renderAndCompare(ri, inside, cam, 40, 24);
    EXPECT_EQ(rep.hits + rep.ambiguous, rep.pixels);
}

TEST(GBufferTest, CoarseLevelsMatchTheReferenceOfTheirSpheres) {
    // Every instance forced to coarse level L: the frame must be the exact ray-sphere image of
    // that level's cluster spheres (the reference reads them from the LOD sets, not the
    // kernel's packing), ids naming each cluster's representative atom, albedo its colour.
    // Automatic choice: with a huge pixel budget every instance takes its coarsest level.
    Scene scene = makeSpheresScene(4000, 13);
    ProceduralSpec spec;
    spec.massDa = 30000.0;
    scene.templates.push_back(makeProceduralMolecule("protein", spec)); // ~1800 atoms: three levels
    for (size_t i = 0; i < scene.instances.size(); i += 7)
        scene.instances[i].templateIndex = 3;
    scene.finalize();
    Rig r(scene);
    const auto& lod = r.pass.lodLevels();
    ASSERT_EQ(lod[3].levels.size(), 3u);
    const int W = 160, H = 112;
    for (int level = 1; level <= 3; ++level) {
        SCOPED_TRACE("level " + std::to_string(level));
        r.pass.setLod({true, 1.0f, level});
        const Camera cam = cameraFor(scene, W, H, {0.3, -0.2, -1});
        const GBufferStats st = r.render(cam, W, H);
        EXPECT_EQ(st.instancesAtLevel[0], 0u);
        const Report rep = compareWithReference(r, scene, cam, {}, &lod, level);
        EXPECT_EQ(rep.mismatches, 0u) << summary(rep);
        EXPECT_LE(double(rep.ambiguous), 0.002 * double(rep.pixels)) << summary(rep);
        EXPECT_GT(rep.hits, rep.pixels / 20);
    }
    r.pass.setLod({true, 1e4f, -1});
    const Camera cam = cameraFor(scene, W, H, {-1, 0.2, 0.3});
    const GBufferStats st = r.render(cam, W, H);
    EXPECT_EQ(st.instancesAtLevel[0], 0u);
    const Report rep = compareWithReference(r, scene, cam, {}, &lod, 3);
    EXPECT_EQ(rep.mismatches, 0u) << summary(rep);
    // LOD off again: atoms, exactly as before.
    r.pass.setLod({});
    renderAndCompare(r, scene, cam, W, H);
}

} // namespace
} // namespace semshade
