#include "passes/GBufferPass.hpp"

#include "shared/gbuffer_types.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace semshade {

FrameSize FrameSize::of(int width, int height) {
    FrameSize s;
    s.width = width;
    s.height = height;
    s.pitch = static_cast<int>(cl::roundUp(size_t(width), SEMSHADE_TILE));
    s.paddedHeight = static_cast<int>(cl::roundUp(size_t(height), SEMSHADE_TILE));
    return s;
}

void GBuffer::allocate(cl::Context& ctx, const FrameSize& s) {
    if (position.get() && size.pitch == s.pitch && size.paddedHeight == s.paddedHeight) {
        size = s;
        return;
    }
    size = s;
    const size_t n = s.plane() * 4;
    position = ctx.createBuffer(3 * n);
    normal = ctx.createBuffer(3 * n);
    depth = ctx.createBuffer(n);
    instanceId = ctx.createBuffer(n);
    atomId = ctx.createBuffer(n);
    albedo = ctx.createBuffer(n);
}

size_t GBuffer::deviceBytes() const {
    return position.bytes + normal.bytes + depth.bytes + instanceId.bytes + atomId.bytes + albedo.bytes;
}

GBufferPass::GBufferPass(cl::Context& ctx) : ctx_(ctx) {}

void GBufferPass::ensure(cl::Buffer& b, size_t bytes) {
    if (b.get() && b.bytes >= bytes) return;
    // Grow geometrically so camera moves do not reallocate every frame.
    b = ctx_.createBuffer(std::max(bytes, b.bytes + b.bytes / 2));
}

void GBufferPass::setScene(const Scene& scene) {
    scene_ = &scene;
    std::vector<glm::vec4> atoms;
    std::vector<uint32_t> colors;
    templateAtomOffset_.clear();
    for (const auto& t : scene.templates) {
        templateAtomOffset_.push_back(static_cast<uint32_t>(atoms.size()));
        atoms.insert(atoms.end(), t.atoms.begin(), t.atoms.end());
        colors.insert(colors.end(), t.colors.begin(), t.colors.end());
    }
    atoms_ = ctx_.createBuffer(atoms.size() * sizeof(glm::vec4), CL_MEM_READ_ONLY);
    atomColors_ = ctx_.createBuffer(colors.size() * 4, CL_MEM_READ_ONLY);
    ctx_.write(atoms_, atoms);
    ctx_.write(atomColors_, colors);
}

GBufferStats GBufferPass::render(const Camera& cam, const FrameSize& size, GBuffer& out) {
    if (!scene_) throw std::logic_error("GBufferPass::render before setScene");
    const Scene& scene = *scene_;
    out.allocate(ctx_, size);

    SemshadeGBufferParams P{};
    P.width = uint32_t(size.width);
    P.height = uint32_t(size.height);
    P.pitch = uint32_t(size.pitch);
    P.tilesX = uint32_t(size.pitch / SEMSHADE_TILE);
    P.tilesY = uint32_t(size.paddedHeight / SEMSHADE_TILE);
    P.slices = kSlices;
    P.orthographic = cam.orthographic ? 1u : 0u;
    P.tanHalfFovY = float(cam.tanHalfFovY);
    P.orthoHalfHeight = float(cam.orthoHalfHeight);
    P.aspect = float(cam.aspect);
    P.nearZ = float(cam.nearClip);

    // Frustum-cull instances by bounding sphere, in double, camera-relative.
    const glm::dmat3 view = cam.viewRotation();
    const double sx = (cam.orthographic ? cam.orthoHalfHeight : cam.tanHalfFovY) * cam.aspect;
    const double sy = cam.orthographic ? cam.orthoHalfHeight : cam.tanHalfFovY;
    const double nx = std::sqrt(1.0 + sx * sx), ny = std::sqrt(1.0 + sy * sy);
    std::vector<SemshadeVisibleInstance> visible;
    std::vector<SemshadeChunk> chunks;
    double zmin = std::numeric_limits<double>::max(), zmax = -zmin;
    GBufferStats stats;
    for (size_t i = 0; i < scene.instances.size(); ++i) {
        const Instance& inst = scene.instances[i];
        const MoleculeTemplate& t = scene.templates[inst.templateIndex];
        if (t.atoms.empty()) continue;
        const glm::dvec3 c = cam.toView(inst.position + inst.rotation * glm::dvec3(t.boundsCentre));
        const double R = t.boundsRadius;
        if (c.z + R < cam.nearClip) continue;
        if (cam.orthographic) {
            if (std::abs(c.x) > sx + R || std::abs(c.y) > sy + R) continue;
        } else {
            if ((c.x - sx * c.z) / nx > R || (-c.x - sx * c.z) / nx > R) continue;
            if ((c.y - sy * c.z) / ny > R || (-c.y - sy * c.z) / ny > R) continue;
        }
        zmin = std::min(zmin, c.z - R);
        zmax = std::max(zmax, c.z + R);

        SemshadeVisibleInstance vi{};
        const glm::dmat3 m = view * glm::mat3_cast(inst.rotation);
        for (int r = 0; r < 3; ++r)
            for (int col = 0; col < 3; ++col) vi.rot[r * 3 + col] = float(m[col][r]);
        const glm::dvec3 tr = cam.toView(inst.position);
        vi.trans[0] = float(tr.x);
        vi.trans[1] = float(tr.y);
        vi.trans[2] = float(tr.z);
        vi.atomOffset = templateAtomOffset_[inst.templateIndex];
        vi.instanceId = uint32_t(i);
        vi.color = inst.color;
        const uint32_t v = uint32_t(visible.size());
        visible.push_back(vi);
        const uint32_t n = uint32_t(t.atoms.size());
        for (uint32_t first = 0; first < n; first += SEMSHADE_CHUNK)
            chunks.push_back({v, first, std::min<uint32_t>(SEMSHADE_CHUNK, n - first), 0});
        stats.visibleAtoms += n;
    }
    stats.visibleInstances = visible.size();
    stats.slices = kSlices;

    const size_t slots = chunks.size() * SEMSHADE_CHUNK;
    constexpr size_t kMaxSlots = size_t(1) << 30;
    if (slots > kMaxSlots)
        throw std::runtime_error("the view holds " + std::to_string(stats.visibleAtoms) +
                                 " visible atoms; the G-buffer limit is about 1e9 (move closer or use LOD)");
    P.sphereSlots = uint32_t(slots);
    zmin = std::max(zmin, cam.nearClip);
    const double range = zmax > zmin ? zmax - zmin : 1.0;
    P.sliceZ0 = float(zmin);
    P.sliceDepth = float(range / kSlices);
    P.invSliceDepth = 1.0f / P.sliceDepth;

    const size_t bins = size_t(P.tilesX) * P.tilesY * kSlices;
    ensure(instances_, visible.size() * sizeof(SemshadeVisibleInstance));
    ensure(chunks_, chunks.size() * sizeof(SemshadeChunk));
    ensure(spheres_, slots * 16);
    ensure(rects_, slots * 16);
    ensure(binCounts_, bins * 4);
    ensure(binStart_, (bins + 1) * 4);
    ensure(cursor_, bins * 4);
    ctx_.write(instances_, visible);
    ctx_.write(chunks_, chunks);
    ctx_.fill(binCounts_, 0u, bins * 4);

    const size_t local1d = 64;
    if (slots > 0) {
        cl_kernel k = ctx_.kernel("gbuffer.cl", "gbuffer_transform_count");
        cl::setArgs(k, chunks_, instances_, atoms_, P, spheres_, rects_, binCounts_);
        ctx_.launch(kName, k, {cl::roundUp(slots, local1d), 1}, {local1d, 1}, 1);
    }

    // Exclusive scan on the host: one small read-back, far below the shading cost.
    std::vector<uint32_t> start(bins + 1);
    ctx_.read(binCounts_, start.data(), bins * 4);
    uint64_t total = 0;
    for (size_t b = 0; b < bins; ++b) {
        const uint32_t c = start[b];
        start[b] = uint32_t(total);
        total += c;
    }
    if (total > 0xffffffffull)
        throw std::runtime_error("G-buffer bins overflow (" + std::to_string(total) + " tile entries)");
    start[bins] = uint32_t(total);
    stats.binEntries = size_t(total);
    ensure(entries_, size_t(total) * 4);
    ctx_.write(binStart_, start);
    SEMSHADE_CL(clEnqueueCopyBuffer(ctx_.queue(), binStart_.get(), cursor_.get(), 0, 0, bins * 4, 0, nullptr,
                                    nullptr));
    if (total > 0) {
        cl_kernel k = ctx_.kernel("gbuffer.cl", "gbuffer_bin_fill");
        cl::setArgs(k, P, spheres_, rects_, cursor_, entries_);
        ctx_.launch(kName, k, {cl::roundUp(slots, local1d), 1}, {local1d, 1}, 1);
    }

    cl_kernel k = ctx_.kernel("gbuffer.cl", "gbuffer_shade");
    const uint32_t plane = uint32_t(size.plane());
    cl::setArgs(k, P, spheres_, rects_, binStart_, entries_, chunks_, instances_, atomColors_, plane, out.position,
                out.normal, out.depth, out.instanceId, out.atomId, out.albedo);
    const size_t lanes = size_t(ctx_.lanes());
    ctx_.launch(kName, k, {size_t(size.pitch) / lanes, size_t(size.paddedHeight)},
                {SEMSHADE_TILE / lanes, SEMSHADE_TILE}, 2);

    stats.deviceBytes = out.deviceBytes() + atoms_.bytes + atomColors_.bytes + instances_.bytes + chunks_.bytes +
                        spheres_.bytes + rects_.bytes + binCounts_.bytes + binStart_.bytes + cursor_.bytes +
                        entries_.bytes;
    return stats;
}

} // namespace semshade
