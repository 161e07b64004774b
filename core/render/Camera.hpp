// The camera: looks at the scene centre from `distance` Å along `viewDir` (the direction from
// camera to centre). View space is right-handed-on-screen: x right, y up, z forward into the
// scene, so view z is the linear depth. All host math is double; the device only ever sees
// camera-relative floats, which keeps depth precise for scenes far from the origin.
#pragma once

#include "scene/Scene.hpp"

#include <optional>

namespace semshade {

struct CameraSpec {
    std::optional<double> distance; ///< camera → scene centre, Å; default frames the scene
    glm::dvec3 viewDir{0.0, 0.0, -1.0};
    glm::dvec3 up{0.0, 1.0, 0.0};
    double fovYDegrees = 40.0;
    std::optional<double> orthoHeight; ///< set → orthographic with this view height in Å
};

struct Camera {
    glm::dvec3 position{0.0};
    glm::dvec3 target{0.0};
    glm::dvec3 right{1, 0, 0}, up{0, 1, 0}, forward{0, 0, 1};
    bool orthographic = false;
    double tanHalfFovY = 0.0;     ///< perspective only
    double orthoHalfHeight = 0.0; ///< orthographic only
    double nearClip = 0.0;        ///< view-z below which nothing is drawn
    double aspect = 1.0;          ///< width / height
    double distance = 0.0;        ///< camera → target, the quantity semantic levels use
    /// Subpixel offset of every pixel's sample from its centre, in pixels (x right, y down),
    /// in [-0.5, 0.5): progressive refinement moves the pixel grid per frame to antialias.
    double pixelJitterX = 0.0, pixelJitterY = 0.0;

    glm::dvec3 toView(const glm::dvec3& world) const {
        const glm::dvec3 d = world - position;
        return {glm::dot(d, right), glm::dot(d, up), glm::dot(d, forward)};
    }
    glm::dmat3 viewRotation() const; ///< rows right, up, forward
    bool operator==(const Camera&) const = default;
};

/// Builds the camera for an image of `width`×`height`. Throws std::invalid_argument for a zero
/// view direction, an up vector parallel to it, or a field of view outside (0, 179) degrees.
Camera makeCamera(const Scene& scene, const CameraSpec& spec, int width, int height);

/// Distance at which the scene's bounding sphere fills the view.
double framingDistance(const Scene& scene, const CameraSpec& spec, double aspect);

} // namespace semshade
