// ShadowMarchPass (kernels/shadow_march.cl): key-light shadows ⊗9 by marching the depth buffer
// from each receiving pixel toward the light, hierarchy-aware (a caster in the receiver's own
// region is ignored when FrameInputs::semantic). Output: 1 float plane, the fraction of the key
// light blocked — 0 or 1 per pixel at one level, (1 − t)·b_k + t·b_k+1 between two levels; the
// shadow blur softens it. Composite applies shadowStrength.
#pragma once

#include "passes/FrameInputs.hpp"
#include "preset/Settings.hpp"
#include "shared/shadow_types.h"

namespace semshade {

class ShadowMarchPass {
  public:
    static constexpr const char* kName = "shadow";
    /// Bias (a step must lie this many pixel footprints behind a surface to be blocked) and the
    /// start's height above its own surface, in footprints at the step's / receiver's depth.
    /// A plane seen at angle θ cannot shadow itself through depth quantisation (half a pixel
    /// times its depth slope) when height ≥ footprint · (sin θ / 2 − bias · cos θ), i.e. height
    /// ≥ half a footprint at grazing view; 0.75 keeps a margin (the grazing-view test fails
    /// below 0.5). Smaller values move the shadow's edge closer to the analytic one.
    static constexpr float kBiasPixels = 0.5f;
    static constexpr float kOffsetPixels = 0.75f;

    explicit ShadowMarchPass(cl::Context& ctx) : ctx_(ctx) {}

    /// Marches s.shadowSteps steps over s.shadowMaxDistance Å toward s.key.direction (view
    /// space, toward the light; normalised here, a zero vector casts nothing), with surfaces
    /// s.shadowThickness Å thick. Writes every pixel of the padded plane of `shadow`
    /// (allocated or grown here). One launch, recorded under kName.
    void run(const FrameInputs& in, const Settings& s, cl::Buffer& shadow);

    /// The kernel parameters (exposed for the test reference).
    static SemshadeShadowParams params(const FrameInputs& in, const Settings& s);

  private:
    cl::Context& ctx_;
};

} // namespace semshade
