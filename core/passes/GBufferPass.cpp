// GBufferPass: host culling, LOD choice, chunking, and the transform, bin and shade launches of gbuffer.cl.
#include "passes/GBufferPass.hpp"

#include "io/Srgb.hpp"
#include "passes/FrameInputs.hpp"
#include "scene/MortonOrder.hpp"
#include "scene/MultiscaleColors.hpp"
#include "shared/gbuffer_types.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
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
    // Buffers of the right size are kept, whoever allocated them (the frame graph does).
    size = s;
    const size_t n = s.plane() * 4;
    ensureBuffer(ctx, position, 3 * n);
    ensureBuffer(ctx, normal, 3 * n);
    ensureBuffer(ctx, depth, n);
    ensureBuffer(ctx, instanceId, n);
    ensureBuffer(ctx, atomId, n);
    ensureBuffer(ctx, albedo, n);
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

void GBufferPass::setScene(const Scene& scene, const LodBuildOptions& lodBuild) {
    scene_ = &scene;
    lodBuild_ = lodBuild;
    lodSets_.clear();
    lodBuilt_ = false;
    lodBuildMs_ = 0.0;
    upload();
}

const std::vector<TemplateLod>& GBufferPass::lodLevels() {
    if (!scene_) throw std::logic_error("GBufferPass::lodLevels before setScene");
    if (!lodBuilt_) {
        const auto t0 = std::chrono::steady_clock::now();
        lodSets_ = buildSceneLod(*scene_, lodBuild_, ctx_.progress());
        lodBuildMs_ =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        lodBuilt_ = true;
        upload();
    }
    return lodSets_;
}

void GBufferPass::setAtomColors(std::vector<std::vector<PackedColor>> colors) {
    if (colors == atomColorOverride_) return;
    atomColorOverride_ = std::move(colors);
    if (scene_) upload();
}

void GBufferPass::setAtomShade(float weight) {
    atomShadeWeight_ = weight;
    if (weight > 0.0f && !atomShadeWanted_) {
        atomShadeWanted_ = true;
        if (scene_) upload();
    }
}

namespace {

/// Colours of a coarse level from per-atom colours: each sphere the mean of its members in
/// linear light (LodSpheres' own averaging), alpha the mean alpha.
std::vector<uint32_t> clusterColors(const LodLevel& L, const std::vector<PackedColor>& atomColors) {
    std::vector<std::array<double, 4>> sum(L.spheres.size(), {0.0, 0.0, 0.0, 0.0});
    std::vector<uint32_t> count(L.spheres.size(), 0);
    for (size_t a = 0; a < L.clusterOf.size() && a < atomColors.size(); ++a) {
        const uint32_t c = atomColors[a], k = L.clusterOf[a];
        for (int ch = 0; ch < 3; ++ch)
            sum[k][size_t(ch)] += io::srgbToLinear(double(c >> (8 * ch) & 0xffu) / 255.0);
        sum[k][3] += double(c >> 24);
        count[k]++;
    }
    std::vector<uint32_t> out(L.spheres.size());
    for (size_t k = 0; k < out.size(); ++k) {
        const double n = std::max<uint32_t>(count[k], 1);
        uint32_t c = uint32_t(std::lround(sum[k][3] / n)) << 24;
        for (int ch = 0; ch < 3; ++ch)
            c |= uint32_t(std::lround(io::linearToSrgb(sum[k][size_t(ch)] / n) * 255.0)) << (8 * ch);
        out[k] = c;
    }
    return out;
}

} // namespace

void GBufferPass::upload() {
    const Scene& scene = *scene_;
    std::vector<glm::vec4> atoms;
    std::vector<uint32_t> colors, sphereAtom;
    std::vector<float> shade; // per sphere: the multiscale atom level's Oklab scale
    const auto scaleOf = [&](const MoleculeTemplate& m, uint32_t a) {
        return MultiscaleColors::elementScale(a < m.elements.size() ? m.elements[a] : std::string());
    };
    const auto colorsOf = [&](size_t t) -> const std::vector<PackedColor>& {
        return t < atomColorOverride_.size() ? atomColorOverride_[t] : scene.templates[t].colors;
    };
    levelRange_.assign(scene.templates.size(), {});
    templateLevels_.assign(scene.templates.size(), 0);
    templateReach_.assign(scene.templates.size(), 0.0f);
    for (size_t t = 0; t < scene.templates.size(); ++t) {
        const MoleculeTemplate& m = scene.templates[t];
        levelRange_[t][0] = {uint32_t(atoms.size()), uint32_t(m.atoms.size()), 0.0f};
        // In Morton order: a 16-atom chunk is then a compact cluster that spans few tiles (the
        // procedural molecules' lattice order made chunks 16-atom lines over ~10 tiles, and
        // each tile tested all 16 spheres). sphereAtom keeps the template's own atom ids.
        for (const uint32_t a : mortonOrder(m.atoms)) {
            atoms.push_back(m.atoms[a]);
            colors.push_back(colorsOf(t)[a]);
            sphereAtom.push_back(a);
            if (atomShadeWanted_) shade.push_back(scaleOf(m, a));
        }
        templateReach_[t] = m.boundsRadius;
    }
    // Coarse levels after all atoms, so level-0 offsets do not depend on whether they exist.
    for (size_t t = 0; t < lodSets_.size(); ++t) {
        const auto& levels = lodSets_[t].levels;
        templateLevels_[t] = std::min<int>(int(levels.size()), kMaxLodLevels);
        for (int l = 0; l < templateLevels_[t]; ++l) {
            const LodLevel& L = levels[size_t(l)];
            levelRange_[t][size_t(l) + 1] = {uint32_t(atoms.size()), uint32_t(L.spheres.size()),
                                             L.typicalRadius};
            atoms.insert(atoms.end(), L.spheres.begin(), L.spheres.end());
            if (t < atomColorOverride_.size()) {
                const std::vector<uint32_t> c = clusterColors(L, atomColorOverride_[t]);
                colors.insert(colors.end(), c.begin(), c.end());
            } else {
                colors.insert(colors.end(), L.colors.begin(), L.colors.end());
            }
            sphereAtom.insert(sphereAtom.end(), L.atom.begin(), L.atom.end());
            if (atomShadeWanted_)
                for (const uint32_t a : L.atom)
                    shade.push_back(scaleOf(scene.templates[t], a));
            // A cluster sphere may bulge past the atoms' bounding sphere: culling uses both.
            for (const auto& sp : L.spheres)
                templateReach_[t] = std::max(
                    templateReach_[t], glm::length(glm::vec3(sp) - scene.templates[t].boundsCentre) + sp.w);
        }
    }
    // The transform reads whole vectors of SEMSHADE_CHUNK atoms; the last chunk may read past
    // the end (those lanes are masked).
    atoms.resize(atoms.size() + SEMSHADE_CHUNK, glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
    colors.resize(std::max<size_t>(colors.size(), 1));
    sphereAtom.resize(std::max<size_t>(sphereAtom.size(), 1));
    shade.resize(std::max<size_t>(shade.size(), 1), 1.0f);
    atoms_ = ctx_.createBuffer(atoms.size() * sizeof(glm::vec4), CL_MEM_READ_ONLY);
    atomColors_ = ctx_.createBuffer(colors.size() * 4, CL_MEM_READ_ONLY);
    sphereAtom_ = ctx_.createBuffer(sphereAtom.size() * 4, CL_MEM_READ_ONLY);
    ctx_.write(atoms_, atoms);
    ctx_.write(atomColors_, colors);
    ctx_.write(sphereAtom_, sphereAtom);
    atomShade_ = ctx_.createBuffer(shade.size() * 4, CL_MEM_READ_ONLY);
    ctx_.write(atomShade_, shade);
}

void GBufferPass::cull(const Camera& cam, int height, GBufferStats& stats) {
    // Frustum-cull instances by bounding sphere, in double, camera-relative.
    const Scene& scene = *scene_;
    const glm::dmat3 view = cam.viewRotation();
    const double sx = (cam.orthographic ? cam.orthoHalfHeight : cam.tanHalfFovY) * cam.aspect;
    const double sy = cam.orthographic ? cam.orthoHalfHeight : cam.tanHalfFovY;
    const double nx = std::sqrt(1.0 + sx * sx), ny = std::sqrt(1.0 + sy * sy);
    constexpr uint64_t kMaxSlots = uint64_t(1) << 30;
    const bool lod = lod_.enabled;
    if (lod) lodLevels();
    // Pixels per Å: at unit depth (perspective, divided by the depth below) or everywhere.
    const double pixelsPerUnit = 0.5 * height / (cam.orthographic ? cam.orthoHalfHeight : cam.tanHalfFovY);
    visible_.clear();
    centres_.clear();
    zmin_ = std::numeric_limits<double>::max();
    zmax_ = -zmin_;
    for (size_t i = 0; i < scene.instances.size(); ++i) {
        const Instance& inst = scene.instances[i];
        const MoleculeTemplate& t = scene.templates[inst.templateIndex];
        if (t.atoms.empty() || (i < shown_.size() && !shown_[i])) continue;
        const glm::dvec3 c = cam.toView(inst.position + inst.rotation * glm::dvec3(t.boundsCentre));
        const double R = templateReach_[inst.templateIndex];
        if (c.z + R < cam.nearClip) continue;
        if (cam.orthographic) {
            if (std::abs(c.x) > sx + R || std::abs(c.y) > sy + R) continue;
        } else {
            if ((c.x - sx * c.z) / nx > R || (-c.x - sx * c.z) / nx > R) continue;
            if ((c.y - sy * c.z) / ny > R || (-c.y - sy * c.z) / ny > R) continue;
        }
        zmin_ = std::min(zmin_, c.z - R);
        zmax_ = std::max(zmax_, c.z + R);

        // Level of detail: the coarsest level whose spheres project no larger than
        // lod_.pixels at the instance's nearest point (the camera inside its bounds: atoms).
        const auto& range = levelRange_[inst.templateIndex];
        int level = 0;
        if (lod) {
            const int levels = templateLevels_[inst.templateIndex];
            if (lod_.forceLevel >= 0) {
                level = std::min(lod_.forceLevel, levels);
            } else {
                const double nearest = c.z - R;
                const double scale = cam.orthographic         ? pixelsPerUnit
                                     : nearest > cam.nearClip ? pixelsPerUnit / nearest
                                                              : std::numeric_limits<double>::infinity();
                for (int l = levels; l > 0 && level == 0; --l)
                    if (double(range[size_t(l)].radius) * scale <= double(lod_.pixels)) level = l;
            }
        }
        stats.instancesAtLevel[size_t(level)]++;

        SemshadeVisibleInstance vi{};
        const glm::dmat3 m = view * glm::mat3_cast(inst.rotation);
        for (int r = 0; r < 3; ++r)
            for (int col = 0; col < 3; ++col)
                vi.rot[r * 3 + col] = float(m[col][r]);
        const glm::dvec3 tr = cam.toView(inst.position);
        vi.trans[0] = float(tr.x);
        vi.trans[1] = float(tr.y);
        vi.trans[2] = float(tr.z);
        vi.atomOffset = range[size_t(level)].offset;
        vi.instanceId = uint32_t(i);
        vi.color = i < instanceColors_.size() ? instanceColors_[i] : inst.color;
        // Slots are dense, in scene order: they are the tie-break between equal depths.
        vi.firstSlot = uint32_t(stats.visibleAtoms);
        visible_.push_back(vi);
        centres_.push_back(c);
        stats.visibleAtoms += range[size_t(level)].count;
        if (stats.visibleAtoms > kMaxSlots)
            throw std::runtime_error("the view holds more than " + std::to_string(kMaxSlots) +
                                     " visible atoms, the G-buffer's limit (move closer or use LOD)");
    }
    stats.visibleInstances = visible_.size();
}

void GBufferPass::makeChunks(const Camera& cam, const SemshadeGBufferParams& P) {
    // Chunks go in the order of the (tile, slice) bin their instance's centre falls in, so
    // neighbouring count work-items hit the same bin counters and a bin's chunks lie close
    // together for shade (unsorted, transform and shade took 1.5-2x longer). The visible
    // instances follow the same order, so each work-item's instance read streams too. Stable
    // counting sort: deterministic. Only the work order changes; slots keep scene order.
    const double sx = (cam.orthographic ? cam.orthoHalfHeight : cam.tanHalfFovY) * cam.aspect;
    const double sy = cam.orthographic ? cam.orthoHalfHeight : cam.tanHalfFovY;
    const size_t n = visible_.size(), bins = size_t(P.tilesX) * P.tilesY * P.slices;
    key_.resize(n);
    offset_.assign(bins + 1, 0);
    for (size_t v = 0; v < n; ++v) {
        const glm::dvec3& c = centres_[v];
        double u = 0.0, w = 0.0; // screen position in [-1, 1]
        if (cam.orthographic || c.z > cam.nearClip) {
            u = (cam.orthographic ? c.x : c.x / c.z) / sx;
            w = (cam.orthographic ? c.y : c.y / c.z) / sy;
        }
        const double px = std::clamp((u + 1.0) * 0.5 * P.view.width, 0.0, P.view.width - 1.0);
        const double py = std::clamp((1.0 - w) * 0.5 * P.view.height, 0.0, P.view.height - 1.0);
        const double slice = std::clamp(std::floor((c.z - P.sliceZ0) / P.sliceDepth), 0.0, P.slices - 1.0);
        const size_t tile = size_t(py) / SEMSHADE_TILE * P.tilesX + size_t(px) / SEMSHADE_TILE;
        key_[v] = uint32_t(tile * P.slices + size_t(slice));
        offset_[key_[v] + 1]++;
    }
    for (size_t b = 0; b < bins; ++b)
        offset_[b + 1] += offset_[b];
    // Scatter in scene order (sequential reads, random writes: far cheaper than gathering
    // 64-byte instances at random), with each instance's atom count beside it.
    sorted_.resize(n);
    order_.resize(n);
    for (size_t v = 0; v < n; ++v) {
        const uint32_t at = offset_[key_[v]]++;
        sorted_[at] = visible_[v];
        order_[at] = (v + 1 < n ? visible_[v + 1].firstSlot : P.sphereSlots) - visible_[v].firstSlot;
    }
    chunks_.clear();
    for (uint32_t at = 0; at < n; ++at) {
        const uint32_t atoms = order_[at], firstSlot = sorted_[at].firstSlot;
        for (uint32_t first = 0; first < atoms; first += SEMSHADE_CHUNK)
            chunks_.push_back(
                {at, first, std::min<uint32_t>(SEMSHADE_CHUNK, atoms - first), firstSlot + first});
    }
}

GBufferStats GBufferPass::render(const Camera& cam, const FrameSize& size, GBuffer& out) {
    if (!scene_) throw std::logic_error("GBufferPass::render before setScene");
    out.allocate(ctx_, size);

    SemshadeGBufferParams P{};
    P.view = shaderView(cam, size);
    // The G-buffer has always cast its rays with sx rounded as float(half) · float(aspect),
    // where shaderView rounds half · aspect once: the two may differ by one ulp, and the
    // images depend on it, so the G-buffer keeps its rounding.
    const double half = cam.orthographic ? cam.orthoHalfHeight : cam.tanHalfFovY;
    P.view.sx = float(half) * float(cam.aspect);
    P.tilesX = uint32_t(size.pitch / SEMSHADE_TILE);
    P.tilesY = uint32_t(size.paddedHeight / SEMSHADE_TILE);
    P.slices = kSlices;

    const auto hostStart = std::chrono::steady_clock::now();
    GBufferStats stats;
    stats.slices = kSlices;
    cull(cam, size.height, stats);
    const size_t slots = size_t(stats.visibleAtoms);
    P.sphereSlots = uint32_t(slots);
    if (visible_.empty()) zmin_ = zmax_ = cam.nearClip; // nothing to slice; keeps the params finite
    const double zmin = std::max(zmin_, cam.nearClip);
    const double range = zmax_ > zmin ? zmax_ - zmin : 1.0;
    P.sliceZ0 = float(zmin);
    P.sliceDepth = float(range / kSlices);
    P.invSliceDepth = 1.0f / P.sliceDepth;
    makeChunks(cam, P);
    P.chunks = uint32_t(chunks_.size());
    P.atomShadeWeight = atomShadeWanted_ ? atomShadeWeight_ : 0.0f;
    stats.hostMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - hostStart).count();

    const size_t bins = size_t(P.tilesX) * P.tilesY * kSlices;
    ensure(instancesBuf_, sorted_.size() * sizeof(SemshadeVisibleInstance));
    ensure(chunksBuf_, chunks_.size() * sizeof(SemshadeChunk));
    ensure(spheres_, chunks_.size() * SEMSHADE_CHUNK * 16); // float4 centre, radius
    ensure(rects_, chunks_.size() * SEMSHADE_CHUNK * 8);    // uint2 pixel rectangle
    ensure(lists_, chunks_.size() * sizeof(SemshadeBinList));
    ensure(binCounts_, 2 * bins * 4); // listed, then overflow counts
    ensure(binStart_, (bins + 1) * 4);
    ensure(cursor_, bins * 4);
    ctx_.write(instancesBuf_, sorted_);
    ctx_.write(chunksBuf_, chunks_);
    ctx_.fill(binCounts_, 0u, 2 * bins * 4);

    const size_t local1d = 64;
    const size_t chunkItems = cl::roundUp(chunks_.size(), local1d);
    if (slots > 0) {
        cl_kernel k = ctx_.kernel("gbuffer.cl", "gbuffer_transform_count");
        cl::setArgs(k, chunksBuf_, instancesBuf_, atoms_, P, spheres_, rects_, lists_, binCounts_);
        ctx_.launch(kName, k, {chunkItems, 1}, {local1d, 1}, 1);
    }

    // Exclusive scan on the host: one small read-back, far below the shading cost.
    counts_.resize(2 * bins);
    start_.resize(bins + 1);
    overflowStart_.resize(bins);
    ctx_.read(binCounts_, counts_.data(), 2 * bins * 4);
    uint64_t total = 0;
    for (size_t b = 0; b < bins; ++b) {
        start_[b] = uint32_t(total);
        overflowStart_[b] = uint32_t(total + counts_[b]);
        total += uint64_t(counts_[b]) + counts_[bins + b];
    }
    if (total > 0xffffffffull)
        throw std::runtime_error("G-buffer bins overflow (" + std::to_string(total) + " tile entries)");
    start_[bins] = uint32_t(total);
    stats.binEntries = size_t(total);
    ensure(entries_, size_t(total) * 4);
    ctx_.write(binStart_, start_);
    ctx_.write(cursor_, overflowStart_);
    if (total > 0) {
        cl_kernel k = ctx_.kernel("gbuffer.cl", "gbuffer_bin_fill");
        cl::setArgs(k, P, lists_, binStart_, cursor_, entries_);
        ctx_.launch(kName, k, {chunkItems, 1}, {local1d, 1}, 1);
    }

    cl_kernel k = ctx_.kernel("gbuffer.cl", "gbuffer_shade");
    const uint32_t plane = uint32_t(size.plane());
    cl::setArgs(k, P, binStart_, entries_, chunksBuf_, spheres_, rects_, instancesBuf_, atomColors_,
                sphereAtom_, atomShade_, plane, out.position, out.normal, out.depth, out.instanceId,
                out.atomId, out.albedo);
    const size_t lanes = size_t(ctx_.lanes());
    // One work-item per tile on CPUs (16 lanes × 16 rows), per pixel on GPUs: see SHADE_ROWS.
    const size_t rows = lanes == SEMSHADE_TILE ? SEMSHADE_TILE : 1;
    ctx_.launch(kName, k, {size_t(size.pitch) / lanes, size_t(size.paddedHeight) / rows},
                {SEMSHADE_TILE / lanes, SEMSHADE_TILE / rows}, 2);

    stats.deviceBytes = out.deviceBytes() + atoms_.bytes + atomColors_.bytes + sphereAtom_.bytes +
                        atomShade_.bytes + instancesBuf_.bytes + chunksBuf_.bytes + spheres_.bytes +
                        rects_.bytes + lists_.bytes + binCounts_.bytes + binStart_.bytes + cursor_.bytes +
                        entries_.bytes;
    return stats;
}

} // namespace semshade
