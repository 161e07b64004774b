// The moving-camera preview policy (PreviewPolicy.hpp).
#include "workspace/PreviewPolicy.hpp"

#include <algorithm>

namespace semshade {

void PreviewPolicy::observe(const CameraPose& pose, double now) {
    if (last_ && !(*last_ == pose)) lastMove_ = now;
    last_ = pose;
}

bool PreviewPolicy::moving(const Settings& settings, double now) const {
    return settings.previewEnabled && now - lastMove_ < kRestSeconds;
}

ViewDecision PreviewPolicy::decide(const Settings& settings, int viewportW, int viewportH, double renderScale,
                                   const ProgressiveOptions& progressive, double now) const {
    ViewDecision d;
    d.preview = moving(settings, now);
    d.width = std::max(1, int(viewportW * renderScale));
    d.height = std::max(1, int(viewportH * renderScale));
    d.progressive = progressive;
    if (d.preview) {
        d.width = previewExtent(settings, d.width);
        d.height = previewExtent(settings, d.height);
        d.settings = movingCameraSettings(settings);
        d.progressive.maxFrames = 1; // a preview is replaced, never refined
    } else {
        d.settings = settings;
    }
    return d;
}

} // namespace semshade
