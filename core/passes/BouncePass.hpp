// BouncePass: one screen-space indirect bounce (colour bleeding) with a fixed-step sender
// search along cosine-distributed directions (kernels/bounce.cl). Reads depthRegion, flags,
// normals and albedo; writes 3 planes of linear RGB (before the receiver's albedo).
#pragma once

#include "passes/OcclusionPass.hpp"

#include <string>

namespace semshade {

class BouncePass {
  public:
    static constexpr const char* kName = "bounce";
    static constexpr const char* kKernel = "bounce";

    /// `extraOptions` are appended to the program's build options.
    explicit BouncePass(cl::Context& ctx, std::string extraOptions = "");

    /// Writes `out` (allocated to 3 planes of in.size()). Launches are recorded under kName.
    /// Both region levels are handled by one kernel: the sender search is shared and only its
    /// weight, (1 − t) ok_k + t ok_k+1, depends on the level.
    void run(const FrameInputs& in, const Settings& settings, cl::Buffer& out);

    /// The kernel parameters run() uses (lights normalised, A_s = π R² / samples).
    static SemshadeBounceParams params(const FrameInputs& in, const Settings& settings);

  private:
    cl::Context& ctx_;
    std::string options_;
    SampleTable table_;
    cl::Buffer srgbDecode_; ///< srgbDecodeTable(): the senders' albedo
};

} // namespace semshade
