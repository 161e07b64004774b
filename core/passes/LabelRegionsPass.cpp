// LabelRegionsPass: per-instance region and flag tables, and the launch of kernels/label_regions.cl.
#include "passes/LabelRegionsPass.hpp"

#include <algorithm>

namespace semshade {

void LabelRegionsPass::uploadResidues(const Scene& scene) {
    // One table of every template's residue indices (zeros for templates without residues: the
    // whole molecule is one residue), and each instance's offset into it. Scenes without
    // residues never read them: one word each.
    std::vector<uint32_t> base(std::max<size_t>(scene.instances.size(), 1), 0), residues(1, 0);
    if (scene.hasResidues()) {
        std::vector<uint32_t> templateBase(scene.templates.size());
        residues.clear();
        for (size_t t = 0; t < scene.templates.size(); ++t) {
            const MoleculeTemplate& tpl = scene.templates[t];
            templateBase[t] = uint32_t(residues.size());
            if (tpl.residueOfAtom.empty())
                residues.resize(residues.size() + tpl.atoms.size(), 0);
            else
                residues.insert(residues.end(), tpl.residueOfAtom.begin(), tpl.residueOfAtom.end());
        }
        if (residues.empty()) residues.push_back(0);
        for (size_t i = 0; i < scene.instances.size(); ++i)
            base[i] = templateBase[scene.instances[i].templateIndex];
    }
    ensureBuffer(ctx_, residueBase_, base.size() * 4);
    ensureBuffer(ctx_, residueOfAtom_, residues.size() * 4);
    ctx_.write(residueBase_, base);
    ctx_.write(residueOfAtom_, residues);
    residueScene_ = &scene;
}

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
    if (residueScene_ != &scene) uploadResidues(scene);
    out.allocate(ctx_, gbuffer.size);
    cl_kernel k = ctx_.kernel("label_regions.cl", "label_regions");
    cl::setArgs(k, gbuffer.depth, gbuffer.instanceId, gbuffer.atomId, regionK_, regionK1_, flags_,
                out.depthRegion, out.flags, out.regionK, out.regionK1, residueBase_, residueOfAtom_);
    ctx_.launch(kName, k, {gbuffer.size.plane(), 1}, {64, 1}, 1);
}

} // namespace semshade
