// Orbit camera of the studio: rotates about a target (the scene centre plus a pan offset),
// zooms by changing the camera distance, pans in the view plane. Pure math, no UI: the
// viewport feeds it pixel deltas, the render worker gets the resulting Camera.
#pragma once

#include "render/Camera.hpp"
#include "scene/Scene.hpp"

namespace semshade::studio {

class CameraController {
  public:
    /// Frames `scene` for an image of aspect `aspect` (width / height).
    CameraController(const Scene& scene, double aspect = 16.0 / 9.0);

    /// Back to the framing view (looking down -z, y up, no pan).
    void reset(double aspect);

    /// Orbit by a mouse drag: the scene turns with the cursor (drag right → the scene turns
    /// right). `radiansPerPixel` sets the speed.
    void orbitPixels(double dx, double dy, double radiansPerPixel = 0.008);
    /// Orbit by angles: yaw about the camera's up axis, pitch about its right axis.
    void orbit(double yaw, double pitch);
    /// Pan by a drag of (dx, dy) pixels in a viewport `viewportHeight` pixels high: the point
    /// under the cursor follows the cursor (at the target's depth).
    void panPixels(double dx, double dy, double viewportHeight);
    /// Zoom by wheel steps (positive: closer); distance × zoomFactor^steps, clamped.
    void zoom(double steps);
    void setDistance(double d);
    /// Looks at the scene centre (no pan) along `viewDir` with `up` from `distance` (clamped),
    /// as a preset's camera bookmark does. Returns false, unchanged, for a zero, non-finite or
    /// parallel pair of vectors.
    bool setView(const glm::dvec3& viewDir, const glm::dvec3& up, double distance);

    /// Distance from the camera to the orbit target.
    double orbitDistance() const { return distance_; }
    /// Distance from the camera to the scene centre: the quantity semantic levels use.
    double sceneDistance() const;
    double minDistance() const { return minDistance_; }
    double maxDistance() const { return maxDistance_; }
    const glm::dvec3& viewDir() const { return viewDir_; }
    const glm::dvec3& up() const { return up_; }
    const glm::dvec3& pan() const { return pan_; }
    double fovYDegrees() const { return fovY_; }

    /// The camera for an image of width × height (throws std::invalid_argument for an empty size).
    Camera camera(int width, int height) const;

    static constexpr double kZoomFactor = 0.85; ///< distance multiplier per wheel step closer

  private:
    void orthonormalise();

    const Scene* scene_;
    glm::dvec3 centre_{0.0};
    glm::dvec3 viewDir_{0.0, 0.0, -1.0};
    glm::dvec3 up_{0.0, 1.0, 0.0};
    glm::dvec3 pan_{0.0};
    double distance_ = 1.0;
    double fovY_ = 40.0;
    double minDistance_ = 0.5, maxDistance_ = 1e7;
};

} // namespace semshade::studio
