// OcclusionPass: semantic screen-space directional occlusion, near × far radius
// (kernels/occlusion.cl). Reads the packed depthRegion, flags and normals; writes the 4-plane
// occlusion buffer (directional environment light R, G, B and visibility V).
//
// Kernel choice: with FrameInputs::twoLevels (and the region test on) the two-level variant
// evaluates regions k and k+1 in one sample loop and blends with t; otherwise the one-level
// variant evaluates level k (t < 0.5) or level k+1 (t ≥ 0.5, i.e. t == 1) alone. Without the
// region test (FrameInputs::semantic false) the levels cannot differ, so one level is run.
#pragma once

#include "passes/FrameInputs.hpp"
#include "preset/Settings.hpp"
#include "shared/gbuffer_types.h"
#include "shared/occlusion_types.h"

#include <cstdint>
#include <string>
#include <vector>

namespace semshade {

/// The `count` hemisphere samples of frame `frameIndex` shared by every pixel before its
/// per-pixel rotation (kernels/shared/sampling.h): Halton bases 2, 3, 5 or hashed random.
std::vector<SemshadeSample> hemisphereSamples(uint32_t count, uint32_t frameIndex, bool halton);

/// Uploads hemisphereSamples() into a device buffer, again only when its arguments change.
class SampleTable {
  public:
    const cl::Buffer& get(cl::Context& ctx, uint32_t count, uint32_t frameIndex, bool halton);

  private:
    cl::Buffer buffer_;
    uint32_t count_ = 0, frameIndex_ = 0;
    bool halton_ = false, valid_ = false;
};

class OcclusionPass {
  public:
    static constexpr const char* kName = "occlusion";
    static constexpr const char* kOneLevelKernel = "occlusion_one_level";
    static constexpr const char* kTwoLevelKernel = "occlusion_two_levels";

    /// `extraOptions` are appended to the program's build options (tests: "-cl-denorms-are-zero").
    explicit OcclusionPass(cl::Context& ctx, std::string extraOptions = "");

    /// Writes `out` (allocated to 4 planes of in.size()). Launches are recorded under kName.
    /// samples = 0 is legal: V = 1 and the analytic unoccluded environment.
    void run(const FrameInputs& in, const Settings& settings, cl::Buffer& out);

    /// The kernel parameters run() uses (tests evaluate the same ones on the host).
    static SemshadeOcclusionParams params(const FrameInputs& in, const Settings& settings);
    /// Whether run() enqueues the two-level kernel for these inputs.
    static bool usesTwoLevels(const FrameInputs& in) { return in.twoLevels && in.semantic; }

  private:
    cl::Context& ctx_;
    std::string options_;
    SampleTable table_;
};

} // namespace semshade
