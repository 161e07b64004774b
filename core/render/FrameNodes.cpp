// FrameNodes (FrameNodes.hpp): each pass's declaration (reads, creates, idle reason) and its
// execution on graph-owned buffers.
#include "render/FrameNodes.hpp"

#include "shared/frame_layout.h"
#include "shared/gbuffer_types.h"
#include "shared/resolve_types.h"

#include <stdexcept>

namespace semshade {

EffectState effectState(const Settings& s, const std::vector<uint32_t>& nodeFlags) {
    uint32_t any = 0;
    for (uint32_t f : nodeFlags)
        any |= f;
    const bool castsOcc = any & SEMSHADE_FLAG_CASTS_OCCLUSION,
               receivesOcc = any & SEMSHADE_FLAG_RECEIVES_OCCLUSION;
    const bool castsShadow = any & SEMSHADE_FLAG_CASTS_SHADOW,
               receivesShadow = any & SEMSHADE_FLAG_RECEIVES_SHADOW;
    EffectState e;
    const std::string mode = std::string("shading.mode is ") + toString(s.mode);
    if (s.mode == ShadingMode::Flat)
        e.occlusion = mode;
    else if (!(s.occlusionStrength > 0.0f))
        e.occlusion = "occlusion.strength is 0";
    else if (s.samples == 0)
        e.occlusion = "occlusion.samples is 0";
    else if (!castsOcc)
        e.occlusion = "no region casts occlusion";
    else if (!receivesOcc)
        e.occlusion = "no region receives occlusion";
    if (s.mode == ShadingMode::Flat || s.mode == ShadingMode::Ssao)
        e.bounce = mode;
    else if (!(s.bounceStrength > 0.0f))
        e.bounce = "bounce.strength is 0";
    else if (!castsOcc)
        e.bounce = "no region casts occlusion (bounce senders)";
    else if (!receivesOcc)
        e.bounce = "no region receives occlusion";
    if (s.mode == ShadingMode::Flat)
        e.shadow = mode;
    else if (!(s.shadowStrength > 0.0f))
        e.shadow = "shadow.strength is 0";
    else if (!(s.key.intensity > 0.0f))
        e.shadow = "light.key.intensity is 0";
    else if (!castsShadow)
        e.shadow = "no region casts shadow";
    else if (!receivesShadow)
        e.shadow = "no region receives shadow";
    const auto draws = [](const OutlineLineSettings& l) { return l.width > 0.0f && l.opacity > 0.0f; };
    if (!s.outlineEnabled)
        e.outline = "outline.enabled is false";
    else if (!draws(s.outlineBoundary) && !draws(s.outlineMolecule) && !draws(s.outlineCrease))
        e.outline = "every outline width or opacity is 0";
    else if (!(any & SEMSHADE_FLAG_OUTLINE))
        e.outline = "no region has the outline flag";
    if (s.fogMode == FogMode::Off)
        e.fog = "fog.mode is off";
    else if (!(s.fogStrength > 0.0f))
        e.fog = "fog.strength is 0";
    return e;
}

FrameNodes::FrameNodes(cl::Context& ctx)
    : ctx_(ctx), gbuffer_(ctx), regions_(ctx), occlusion_(ctx), bounce_(ctx), shadow_(ctx), blur_(ctx),
      outline_(ctx), fog_(ctx), composite_(ctx) {}

const std::string& FrameNodes::idleReason(const FrameSetup& f, int effect) {
    return effect == 0 ? f.off.occlusion : effect == 1 ? f.off.bounce : f.off.shadow;
}

int FrameNodes::blurRadius(const Settings& s, int effect) {
    return effect == 0 ? s.occlusionBlurRadius : effect == 1 ? s.bounceBlurRadius : s.shadowBlurRadius;
}

void FrameNodes::declare(FrameGraph& g, FrameSetup& f) {
    declareGBuffer(g, f);
    declareRegions(g, f);
    for (int e = 0; e < int(kEffects.size()); ++e) {
        const std::string name = kEffects[size_t(e)].name;
        if (f.uploads && f.uploads->count(name)) {
            declareUpload(g, f, name, kEffects[size_t(e)].planes);
            continue;
        }
        declareEffect(g, f, e);
        if (f.accumulate) declareAccumulate(g, f, e);
    }
    for (int e = 0; e < int(kEffects.size()); ++e)
        declareBlur(g, f, e);
    declareOutline(g, f);
    declareFog(g, f);
    declareComposite(g, f);
    if (f.antialias) declareResolve(g, f);
    declareDisplayLinear(g, f);
}

// --- G-buffer and regions: persistent, so refined frames after the first reuse them ------------

void FrameNodes::declareGBuffer(FrameGraph& g, FrameSetup& f) {
    g.addPass(
        GBufferPass::kName,
        [&](FrameGraph::Builder& b) {
            const auto img = [&](const char* name, Element e, int planes) {
                return b.create(name, {e, planes, 1}, Lifetime::Persistent);
            };
            gb_.position = img("position", Element::Float, 3);
            gb_.normal = img("normal", Element::Float, 3);
            gb_.depth = img("depth", Element::Float, 1);
            gb_.instanceId = img("instance-id", Element::Uint, 1);
            gb_.atomId = img("atom-id", Element::Uint, 1);
            gb_.albedo = img("albedo", Element::Uint, 1);
        },
        [this, &f = f](const FrameGraph::Resources& r) {
            if (f.reuse) return; // f.gbufferStats already holds frame 0's
            GBuffer view = gbufferView(r, f.size);
            f.gbufferStats = gbuffer_.render(f.camera, f.size, view);
            if (!f.covered) return;
            // Covered pixels, for refinement's error estimate.
            const std::vector<uint32_t> ids = ctx_.read<uint32_t>(view.instanceId, f.size.plane());
            f.covered->clear();
            for (int y = 0; y < f.size.height; ++y)
                for (int x = 0; x < f.size.width; ++x) {
                    const size_t i = size_t(y) * size_t(f.size.pitch) + size_t(x);
                    if (ids[i] != SEMSHADE_BACKGROUND) f.covered->push_back(uint32_t(i));
                }
        });
}

void FrameNodes::declareRegions(FrameGraph& g, FrameSetup& f) {
    g.addPass(
        LabelRegionsPass::kName,
        [&](FrameGraph::Builder& b) {
            b.read("depth");
            b.read("instance-id");
            b.read("atom-id");
            rg_.depthRegion = b.create("depth-region", {Element::Uint2, 1, 1}, Lifetime::Persistent);
            rg_.flags = b.create("flags", {Element::Uint, 1, 1}, Lifetime::Persistent);
            rg_.regionK = b.create("region", {Element::Uint, 1, 1}, Lifetime::Persistent);
            rg_.regionK1 = b.create("region-next", {Element::Uint, 1, 1}, Lifetime::Persistent);
        },
        [this, &f = f](const FrameGraph::Resources& r) {
            if (f.reuse) return;
            RegionBuffers out = regionsView(r);
            regions_.run(f.scene, f.levels, f.selection, f.nodeFlags, gbufferView(r, f.size), out);
        });
}

void FrameNodes::readGBuffer(FrameGraph::Builder& b) {
    for (const char* n : {"position", "normal", "depth", "instance-id", "atom-id", "albedo"})
        b.read(n);
}

void FrameNodes::readRegions(FrameGraph::Builder& b) {
    for (const char* n : {"depth-region", "flags", "region", "region-next"})
        b.read(n);
}

GBuffer FrameNodes::gbufferView(const FrameGraph::Resources& r, const FrameSize& size) const {
    GBuffer v;
    v.size = size;
    v.position = r.share(gb_.position);
    v.normal = r.share(gb_.normal);
    v.depth = r.share(gb_.depth);
    v.instanceId = r.share(gb_.instanceId);
    v.atomId = r.share(gb_.atomId);
    v.albedo = r.share(gb_.albedo);
    return v;
}

RegionBuffers FrameNodes::regionsView(const FrameGraph::Resources& r) const {
    RegionBuffers v;
    v.depthRegion = r.share(rg_.depthRegion);
    v.flags = r.share(rg_.flags);
    v.regionK = r.share(rg_.regionK);
    v.regionK1 = r.share(rg_.regionK1);
    return v;
}

// --- the screen-space effects ------------------------------------------------------------------

void FrameNodes::runEffect(int effect, const FrameGraph::Resources& r, const FrameSetup& f,
                           FrameGraph::Id out) {
    const GBuffer gbuffer = gbufferView(r, f.size);
    const RegionBuffers regions = regionsView(r);
    FrameInputs in{gbuffer, regions};
    in.view = f.view;
    in.semantic = f.semantic;
    in.twoLevels = f.twoLevels;
    in.t = f.t;
    in.frameIndex = f.frameIndex;
    cl::Buffer dst = r.share(out);
    if (effect == 0)
        occlusion_.run(in, f.settings, dst);
    else if (effect == 1)
        bounce_.run(in, f.settings, dst);
    else
        shadow_.run(in, f.settings, dst);
}

void FrameNodes::declareEffect(FrameGraph& g, FrameSetup& f, int effect) {
    const Effect& e = kEffects[size_t(effect)];
    // A refined frame writes its own sample; accumulate-<effect> folds it into the mean.
    const std::string out = f.accumulate ? std::string(e.name) + "-sample" : std::string(e.name);
    auto id = std::make_shared<FrameGraph::Id>(-1);
    g.addPass(
        e.name,
        [&, id, out](FrameGraph::Builder& b) {
            readGBuffer(b);
            readRegions(b);
            *id = b.create(out, {Element::Float, e.planes, 1});
        },
        [this, &f = f, id, effect](const FrameGraph::Resources& r) { runEffect(effect, r, f, *id); },
        idleReason(f, effect));
}

void FrameNodes::declareAccumulate(FrameGraph& g, FrameSetup& f, int effect) {
    const Effect& e = kEffects[size_t(effect)];
    struct Ids {
        FrameGraph::Id sample = -1, mean = -1, m2 = -1;
    };
    auto ids = std::make_shared<Ids>();
    const std::string pass = std::string("accumulate-") + e.name;
    g.addPass(
        pass,
        [&, ids](FrameGraph::Builder& b) {
            ids->sample = b.read(std::string(e.name) + "-sample");
            ids->mean = b.create(e.name, {Element::Float, e.planes, 1}, Lifetime::Persistent);
            if (e.m2Name) ids->m2 = b.create(e.m2Name, {Element::Float, 1, 1}, Lifetime::Persistent);
        },
        [this, &f = f, &e = e, ids, pass](const FrameGraph::Resources& r) {
            // mean_{n+1} = mean_n + (x − mean_n) / (n + 1); frame 0 copies (kernels/accumulate.cl).
            const size_t plane = f.size.plane();
            const int n = int(f.frameIndex);
            const float weight = 1.0f / float(n + 1);
            const cl_uint first = n == 0 ? 1u : 0u;
            cl_kernel km = ctx_.kernel("accumulate.cl", "accumulate_mean");
            for (int p = 0; p < e.planes; ++p) {
                if (ids->m2 >= 0 && p == e.m2Plane) continue;
                cl::setArgs(km, r[ids->mean], r[ids->sample], cl_uint(size_t(p) * plane), weight, first);
                ctx_.launch(pass, km, {plane, 1}, {64, 1}, 1);
            }
            if (ids->m2 < 0) return;
            cl_kernel kw = ctx_.kernel("accumulate.cl", "accumulate_welford");
            cl::setArgs(kw, r[ids->mean], r[ids->m2], r[ids->sample], cl_uint(size_t(e.m2Plane) * plane),
                        weight, first);
            ctx_.launch(pass, kw, {plane, 1}, {64, 1}, 1);
        },
        idleReason(f, effect));
}

void FrameNodes::declareBlur(FrameGraph& g, FrameSetup& f, int effect) {
    const Effect& e = kEffects[size_t(effect)];
    const std::string pass = std::string("blur-") + e.name, blurred = std::string(e.name) + "-blurred";
    // Antialiased frames blur and composite this frame's own sample: the mean over jittered
    // frames mixes neighbouring surfaces, which only the resolve's filter may do.
    const std::string source = f.antialias ? std::string(e.name) + "-sample" : std::string(e.name);
    const int radius = blurRadius(f.settings, effect);
    if (radius == 0) {
        // Nothing to blur: the blurred name is the effect itself; the pass stays culled.
        g.addPass(
            pass, [&, source](FrameGraph::Builder& b) { b.forward(blurred, b.read(source)); },
            [](const FrameGraph::Resources&) {}, "blur radius is 0");
        return;
    }
    struct Ids {
        FrameGraph::Id src = -1, temp = -1, dst = -1;
    };
    auto ids = std::make_shared<Ids>();
    g.addPass(
        pass,
        [&, ids, pass, blurred, source](FrameGraph::Builder& b) {
            b.read("depth");
            b.read("normal");
            ids->src = b.read(source);
            ids->temp = b.create(pass + "-temp", {Element::Float, e.planes, 1});
            ids->dst = b.create(blurred, {Element::Float, e.planes, 1});
        },
        [this, &f = f, &e = e, ids, pass, radius](const FrameGraph::Resources& r) {
            BlurOptions o;
            o.radius = radius;
            o.depthSigma = f.settings.blurDepthSigma;
            o.normalPower = f.settings.blurNormalPower;
            const GBuffer gbuffer = gbufferView(r, f.size);
            const RegionBuffers regions;
            FrameInputs in{gbuffer, regions};
            in.view = f.view;
            cl::Buffer temp = r.share(ids->temp), dst = r.share(ids->dst);
            blur_.run(pass, in, r[ids->src], e.planes, o, temp, dst);
        },
        idleReason(f, effect));
}

void FrameNodes::declareUpload(FrameGraph& g, FrameSetup& f, const std::string& name, int planes) {
    auto id = std::make_shared<FrameGraph::Id>(-1);
    g.addPass(
        "upload-" + name,
        [&, id, name, planes](FrameGraph::Builder& b) {
            *id = b.create(name, {Element::Float, planes, 1});
        },
        [this, &f = f, id, name, planes](const FrameGraph::Resources& r) {
            const io::Image& img = f.uploads->at(name);
            if (img.width != f.size.width || img.height != f.size.height ||
                int(img.channels.size()) != planes)
                throw std::invalid_argument("upload '" + name + "': image does not match the frame");
            const size_t plane = f.size.plane();
            std::vector<float> planar(plane * size_t(planes), 0.0f);
            for (int y = 0; y < f.size.height; ++y)
                for (int x = 0; x < f.size.width; ++x)
                    for (int c = 0; c < planes; ++c)
                        planar[size_t(c) * plane + size_t(y) * size_t(f.size.pitch) + size_t(x)] =
                            img.floats[(size_t(y) * size_t(img.width) + size_t(x)) * size_t(planes) +
                                       size_t(c)];
            ctx_.write(r[*id], planar);
        });
}

// --- outlines and fog: overlays the composite lays over the shaded image ----------------------

void FrameNodes::declareOutline(FrameGraph& g, FrameSetup& f) {
    auto id = std::make_shared<FrameGraph::Id>(-1);
    g.addPass(
        OutlinePass::kName,
        [&, id](FrameGraph::Builder& b) {
            for (const char* n : {"depth", "instance-id", "region", "region-next", "flags"})
                b.read(n);
            *id = b.create("outline", {Element::Float, 4, 1});
        },
        [this, &f = f, id](const FrameGraph::Resources& r) {
            OutlineFrame of = sceneDepthRange(f.scene, f.camera);
            of.pixelScale = f.pixelScale;
            // The region sets of the selection, whatever the shading mode (outlines are semantic
            // in every mode); the atom level draws no boundaries.
            const int atom = f.levels.atomLevel();
            of.boundaryK = f.selection.levelK != atom;
            of.boundaryK1 = f.selection.twoLevels() && f.selection.levelK1 != atom;
            of.t = f.selection.twoLevels() ? f.selection.t : 0.0f;
            const GBuffer gbuffer = gbufferView(r, f.size);
            const RegionBuffers regions = regionsView(r);
            FrameInputs in{gbuffer, regions};
            in.view = f.view;
            cl::Buffer dst = r.share(*id);
            outline_.prepare(f.scene);
            outline_.run(in, OutlinePass::params(f.settings, of, f.size, f.view), dst);
        },
        f.off.outline);
}

void FrameNodes::declareFog(FrameGraph& g, FrameSetup& f) {
    auto id = std::make_shared<FrameGraph::Id>(-1);
    g.addPass(
        FogPass::kName,
        [&, id](FrameGraph::Builder& b) {
            b.read("depth");
            b.read("instance-id");
            *id = b.create("fog", {Element::Float, 1, 1});
        },
        [this, &f = f, id](const FrameGraph::Resources& r) {
            const OutlineFrame of = sceneDepthRange(f.scene, f.camera);
            cl::Buffer dst = r.share(*id);
            fog_.run(gbufferView(r, f.size), FogPass::params(f.settings, of, f.size), dst);
        },
        f.off.fog);
}

// --- composite ---------------------------------------------------------------------------------

void FrameNodes::declareComposite(FrameGraph& g, FrameSetup& f) {
    struct Ids {
        std::array<FrameGraph::Id, 3> effect{-1, -1, -1};
        FrameGraph::Id fog = -1, outline = -1, composite = -1, display = -1;
    };
    auto ids = std::make_shared<Ids>();
    g.addPass(
        CompositePass::kName,
        [&, ids](FrameGraph::Builder& b) {
            readGBuffer(b);
            // A disabled effect is not read (its producer is culled); an uploaded one is.
            for (int e = 0; e < 3; ++e) {
                const std::string name = kEffects[size_t(e)].name;
                const bool uploaded = f.uploads && f.uploads->count(name);
                if (uploaded)
                    ids->effect[size_t(e)] = b.read(name);
                else if (idleReason(f, e).empty())
                    ids->effect[size_t(e)] = b.read(name + "-blurred");
            }
            if (f.off.fog.empty()) ids->fog = b.read("fog");
            if (f.off.outline.empty()) ids->outline = b.read("outline");
            // An antialiased frame's own image goes to the resolve, which writes the estimate.
            ids->composite = b.create(f.antialias ? "composite-sample" : "composite", {Element::Float, 3, 1});
            ids->display = b.create(f.antialias ? "display-sample" : "display", {Element::Uint, 1, 1});
        },
        [this, &f = f, ids](const FrameGraph::Resources& r) {
            CompositeInputs ci;
            const cl::Buffer* in[3] = {nullptr, nullptr, nullptr};
            for (int e = 0; e < 3; ++e)
                if (ids->effect[size_t(e)] >= 0) in[e] = &r[ids->effect[size_t(e)]];
            ci.occlusion = in[0];
            ci.bounce = in[1];
            ci.shadow = in[2];
            if (ids->fog >= 0) ci.fog = &r[ids->fog];
            if (ids->outline >= 0) ci.outline = &r[ids->outline];
            cl::Buffer composite = r.share(ids->composite), display = r.share(ids->display);
            composite_.run(gbufferView(r, f.size), f.settings, ci, composite, display);
        });
}

// --- antialiasing resolve (refined frames on a jittered grid) -----------------------------------

void FrameNodes::declareResolve(FrameGraph& g, FrameSetup& f) {
    struct Ids {
        FrameGraph::Id sample = -1, instanceId = -1, outline = -1, sum = -1, composite = -1, display = -1;
    };
    auto ids = std::make_shared<Ids>();
    g.addPass(
        CompositePass::kResolveName,
        [&, ids](FrameGraph::Builder& b) {
            ids->sample = b.read("composite-sample");
            ids->instanceId = b.read("instance-id");
            if (f.off.outline.empty()) ids->outline = b.read("outline");
            ids->sum = b.create("resolve-sum", {Element::Float, int(SEMSHADE_RESOLVE_PLANES), 1},
                                Lifetime::Persistent);
            ids->composite = b.create("composite", {Element::Float, 3, 1});
            ids->display = b.create("display", {Element::Uint, 1, 1});
        },
        [this, &f = f, ids](const FrameGraph::Resources& r) {
            ResolveFrame frame;
            frame.jitterX = f.camera.pixelJitterX;
            frame.jitterY = f.camera.pixelJitterY;
            frame.frameIndex = f.frameIndex;
            if (ids->outline >= 0) frame.outline = &r[ids->outline];
            cl::Buffer sum = r.share(ids->sum), composite = r.share(ids->composite),
                       display = r.share(ids->display);
            composite_.resolve(f.size, f.settings, frame, r[ids->sample], r[ids->instanceId], sum, composite,
                               display);
        });
}

void FrameNodes::declareDisplayLinear(FrameGraph& g, FrameSetup& f) {
    struct Ids {
        FrameGraph::Id composite = -1, instanceId = -1, outline = -1, sum = -1, out = -1;
    };
    auto ids = std::make_shared<Ids>();
    g.addPass(
        CompositePass::kDisplayLinearName,
        [&, ids](FrameGraph::Builder& b) {
            if (f.antialias) {
                ids->sum = b.read("resolve-sum");
            } else {
                ids->composite = b.read("composite");
                ids->instanceId = b.read("instance-id");
                if (f.off.outline.empty()) ids->outline = b.read("outline");
            }
            ids->out = b.create("display-linear", {Element::Float, 4, 1});
        },
        [this, &f = f, ids](const FrameGraph::Resources& r) {
            cl::Buffer out = r.share(ids->out);
            if (ids->sum >= 0)
                composite_.displayLinear(f.size, f.settings, nullptr, nullptr, &r[ids->sum], nullptr, out);
            else
                composite_.displayLinear(f.size, f.settings, &r[ids->composite], &r[ids->instanceId], nullptr,
                                         ids->outline >= 0 ? &r[ids->outline] : nullptr, out);
        });
}

} // namespace semshade
