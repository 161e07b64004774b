// OutlinePass and FogPass: parameters and the launches of kernels/outline.cl and kernels/fog.cl.
#include "passes/OutlinePass.hpp"

#include <algorithm>
#include <cmath>

namespace semshade {
namespace {

void setLine(SemshadeOutlineParams& P, uint32_t kind, const OutlineLineSettings& l, float pixelScale) {
    for (int c = 0; c < 3; ++c)
        P.color[kind][c] = l.color[c];
    P.width[kind] = std::max(l.width, 0.0f) * pixelScale;
    P.opacity[kind] = std::clamp(l.opacity, 0.0f, 1.0f);
    P.fade[kind] = std::clamp(l.depthFade, 0.0f, 1.0f);
}

float inverseRange(double from, double to) {
    // A degenerate range makes a step: everything beyond `from` is at the far end.
    return to > from ? float(1.0 / (to - from)) : 1e30f;
}

} // namespace

OutlineFrame sceneDepthRange(const Scene& scene, const Camera& camera) {
    OutlineFrame f;
    const double z = camera.toView(scene.centre()).z, r = scene.bounds().radius();
    f.sceneNear = std::max(z - r, camera.nearClip);
    f.sceneFar = std::max(z + r, f.sceneNear);
    return f;
}

SemshadeOutlineParams OutlinePass::params(const Settings& s, const OutlineFrame& f, const FrameSize& size,
                                          const SemshadeView& view) {
    SemshadeOutlineParams P{};
    // One pixel spans 2·sy/height view units at depth 1 (perspective) or everywhere (ortho).
    const float pixel = view.height > 0 ? 2.0f * view.sy / float(view.height) : 0.0f;
    P.footprint0 = view.orthographic ? pixel : 0.0f;
    P.footprintPerZ = view.orthographic ? 0.0f : pixel;
    const float scale = f.pixelScale > 0.0f ? f.pixelScale : 1.0f;
    setLine(P, SEMSHADE_LINE_CREASE, s.outlineCrease, scale);
    setLine(P, SEMSHADE_LINE_MOLECULE, s.outlineMolecule, scale);
    setLine(P, SEMSHADE_LINE_BOUNDARY, s.outlineBoundary, scale);
    P.fadeNear = float(f.sceneNear);
    P.fadeInvRange = inverseRange(f.sceneNear, f.sceneFar);
    P.creaseJump = s.outlineCreaseJump;
    P.minSize = std::max(s.outlineMinSize, 0.0f) * scale;
    P.levels =
        (f.boundaryK ? SEMSHADE_OUTLINE_LEVEL_K : 0u) | (f.boundaryK1 ? SEMSHADE_OUTLINE_LEVEL_K1 : 0u);
    P.t = f.boundaryK1 ? std::clamp(f.t, 0.0f, 1.0f) : 0.0f;
    const float widest = std::max({P.width[0], P.width[1], P.width[2]});
    P.radius = uint32_t(std::ceil(widest));
    P.width_px = uint32_t(size.width);
    P.height_px = uint32_t(size.height);
    P.pitch = uint32_t(size.pitch);
    P.plane = uint32_t(size.plane());
    return P;
}

void OutlinePass::prepare(const Scene& scene) {
    if (preparedScene_ == &scene && preparedInstances_ == scene.instances.size() && radii_.get()) return;
    std::vector<float> r(scene.instances.size());
    for (size_t i = 0; i < r.size(); ++i)
        r[i] = scene.templates[scene.instances[i].templateIndex].boundsRadius;
    setInstanceRadii(r);
    preparedScene_ = &scene;
    preparedInstances_ = r.size();
}

void OutlinePass::setInstanceRadii(const std::vector<float>& radii) {
    std::vector<float> r = radii;
    if (r.empty()) r.push_back(0.0f); // a buffer must not be empty
    radii_ = ctx_.createBuffer(r.size() * sizeof(float), CL_MEM_READ_ONLY);
    ctx_.write(radii_, r);
    preparedScene_ = nullptr;
}

void OutlinePass::run(const FrameInputs& in, const SemshadeOutlineParams& P, cl::Buffer& outline) {
    const FrameSize size = in.size();
    ensureBuffer(ctx_, outline, 4 * size.plane() * sizeof(float));
    if (size.plane() == 0) return;
    cl_kernel k = ctx_.kernel("outline.cl", "outline");
    const GBuffer& g = in.gbuffer;
    if (!radii_.get()) setInstanceRadii({});
    cl::setArgs(k, P, g.depth, g.instanceId, in.regions.regionK, in.regions.regionK1, in.regions.flags,
                radii_, outline);
    ctx_.launch(kName, k, {size.plane(), 1}, {64, 1}, 1);
}

SemshadeFogParams FogPass::params(const Settings& s, const OutlineFrame& f, const FrameSize& size) {
    SemshadeFogParams P{};
    double start = s.fogStart, end = s.fogEnd;
    if (s.fogUnits == FogUnits::Scene) {
        const double range = f.sceneFar - f.sceneNear;
        start = f.sceneNear + start * range;
        end = f.sceneNear + end * range;
    }
    P.start = float(start);
    P.invRange = inverseRange(start, end);
    P.strength = std::clamp(s.fogStrength, 0.0f, 1.0f);
    P.mode = uint32_t(s.fogMode);
    P.plane = uint32_t(size.plane());
    return P;
}

void FogPass::run(const GBuffer& g, const SemshadeFogParams& P, cl::Buffer& fog) {
    ensureBuffer(ctx_, fog, g.size.plane() * sizeof(float));
    if (g.size.plane() == 0) return;
    cl_kernel k = ctx_.kernel("fog.cl", "fog");
    cl::setArgs(k, P, g.depth, g.instanceId, fog);
    ctx_.launch(kName, k, {g.size.plane(), 1}, {64, 1}, 1);
}

} // namespace semshade
