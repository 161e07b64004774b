// LabelRegionsPass: per-instance region and flag tables, and the launch of kernels/label_regions.cl.
#include "passes/LabelRegionsPass.hpp"

namespace semshade {

void LabelRegionsPass::run(const Scene& scene, const RegionLevels& levels, const LevelSelection& sel,
                           const std::vector<uint32_t>& nodeFlags, const GBuffer& gbuffer,
                           RegionBuffers& out) {
    const size_t n = scene.instances.size();
    if (cachedScene_ != &scene || cachedK_ != sel.levelK || cachedK1_ != sel.levelK1 ||
        cachedNodeFlags_ != nodeFlags) {
        std::vector<uint32_t> rk(n), rk1(n), f(n);
        for (uint32_t i = 0; i < n; ++i) {
            rk[i] = levels.instanceRegion(sel.levelK, i);
            rk1[i] = levels.instanceRegion(sel.levelK1, i);
            f[i] = nodeFlags[scene.instances[i].node];
        }
        ensureBuffer(ctx_, regionK_, n * 4);
        ensureBuffer(ctx_, regionK1_, n * 4);
        ensureBuffer(ctx_, flags_, n * 4);
        ctx_.write(regionK_, rk);
        ctx_.write(regionK1_, rk1);
        ctx_.write(flags_, f);
        cachedScene_ = &scene;
        cachedK_ = sel.levelK;
        cachedK1_ = sel.levelK1;
        cachedNodeFlags_ = nodeFlags;
    }
    out.allocate(ctx_, gbuffer.size);
    cl_kernel k = ctx_.kernel("label_regions.cl", "label_regions");
    cl::setArgs(k, gbuffer.depth, gbuffer.instanceId, gbuffer.atomId, regionK_, regionK1_, flags_,
                out.depthRegion, out.flags, out.regionK, out.regionK1);
    ctx_.launch(kName, k, {gbuffer.size.plane(), 1}, {64, 1}, 1);
}

} // namespace semshade
