// What an interactive view renders: while the camera moves (it changed less than kRestSeconds
// ago) a preview, at the preset's preview resolution and sample counts and never refined (it
// is replaced at once); the first view and a resting camera get full quality and progressive
// refinement. Time is passed in, so the decisions are testable without a clock.
#pragma once

#include "preset/Settings.hpp"
#include "render/Renderer.hpp"

#include <glm/vec3.hpp>
#include <optional>

namespace semshade {

/// The orbit camera's state as far as the picture is concerned.
struct CameraPose {
    glm::dvec3 viewDir{0.0}, up{0.0}, pan{0.0};
    double distance = 0.0;
    bool operator==(const CameraPose&) const = default;
};

/// What to render for one view request.
struct ViewDecision {
    bool preview = false;
    int width = 0, height = 0;      ///< pixels of the frame
    Settings settings;              ///< movingCameraSettings() for a preview
    ProgressiveOptions progressive; ///< maxFrames 1 for a preview
};

class PreviewPolicy {
  public:
    static constexpr double kRestSeconds = 0.2;

    /// The camera as seen at `now`: a pose different from the last one is a move.
    void observe(const CameraPose& pose, double now);
    /// A preview is due: the settings allow it and the camera moved within kRestSeconds.
    bool moving(const Settings& settings, double now) const;
    /// When a moving camera counts as resting (the full view is due then).
    double restsAt() const { return lastMove_ + kRestSeconds; }
    /// The request for a viewport of `viewportW` x `viewportH` window pixels at `renderScale`.
    ViewDecision decide(const Settings& settings, int viewportW, int viewportH, double renderScale,
                        const ProgressiveOptions& progressive, double now) const;

  private:
    std::optional<CameraPose> last_;
    double lastMove_ = -1e9;
};

} // namespace semshade
