// The studio's orbit camera (CameraController.hpp): orbit, pan and zoom math, no UI.
#include "CameraController.hpp"

#include <algorithm>
#include <cmath>

namespace semshade::studio {
namespace {

// Rodrigues: v rotated by `angle` about the unit axis `k`.
glm::dvec3 rotate(const glm::dvec3& v, const glm::dvec3& k, double angle) {
    const double c = std::cos(angle), s = std::sin(angle);
    return v * c + glm::cross(k, v) * s + k * glm::dot(k, v) * (1.0 - c);
}

} // namespace

CameraController::CameraController(const Scene& scene, double aspect)
    : scene_(&scene), centre_(scene.centre()) {
    reset(aspect);
}

void CameraController::reset(double aspect) {
    viewDir_ = {0.0, 0.0, -1.0};
    up_ = {0.0, 1.0, 0.0};
    pan_ = glm::dvec3(0.0);
    CameraSpec spec;
    spec.fovYDegrees = fovY_;
    distance_ = framingDistance(*scene_, spec, aspect > 0.0 ? aspect : 1.0);
    // From inside an atom (0.5 Å) to far enough that the whole scene is a dot.
    minDistance_ = 0.5;
    maxDistance_ = std::max(100.0 * distance_, 1000.0);
}

void CameraController::orthonormalise() {
    viewDir_ = glm::normalize(viewDir_);
    up_ = glm::normalize(up_ - viewDir_ * glm::dot(up_, viewDir_));
}

void CameraController::orbit(double yaw, double pitch) {
    viewDir_ = rotate(viewDir_, up_, yaw);
    // right = forward × up (Camera.cpp's convention), after the yaw.
    const glm::dvec3 right = glm::normalize(glm::cross(viewDir_, up_));
    viewDir_ = rotate(viewDir_, right, pitch);
    up_ = rotate(up_, right, pitch);
    orthonormalise();
}

void CameraController::orbitPixels(double dx, double dy, double radiansPerPixel) {
    // Dragging right moves the camera left around the target (the scene follows the cursor):
    // the view direction turns toward the camera's right, i.e. a negative turn about up.
    // Dragging down (screen y grows downward) moves the camera up: the view direction turns
    // toward -up: a negative turn about right (a positive one turns forward toward +up).
    orbit(-dx * radiansPerPixel, -dy * radiansPerPixel);
}

void CameraController::panPixels(double dx, double dy, double viewportHeight) {
    if (!(viewportHeight > 0.0)) return;
    const double worldPerPixel = 2.0 * distance_ * std::tan(0.5 * glm::radians(fovY_)) / viewportHeight;
    const glm::dvec3 right = glm::normalize(glm::cross(viewDir_, up_));
    // The scene follows the cursor: the camera moves opposite to the drag.
    pan_ += (-dx * right + dy * up_) * worldPerPixel;
}

void CameraController::zoom(double steps) {
    setDistance(distance_ * std::pow(kZoomFactor, steps));
}

void CameraController::setDistance(double d) {
    if (!std::isfinite(d)) return;
    distance_ = std::clamp(d, minDistance_, maxDistance_);
}

bool CameraController::setView(const glm::dvec3& viewDir, const glm::dvec3& up, double distance) {
    const double lv = glm::length(viewDir), lu = glm::length(up);
    if (!(lv > 0.0) || !(lu > 0.0) || !std::isfinite(lv) || !std::isfinite(lu) || !std::isfinite(distance))
        return false;
    if (glm::length(glm::cross(viewDir / lv, up / lu)) < 1e-6) return false;
    viewDir_ = viewDir;
    up_ = up;
    orthonormalise();
    pan_ = glm::dvec3(0.0);
    setDistance(distance);
    return true;
}

double CameraController::sceneDistance() const {
    const glm::dvec3 position = centre_ + pan_ - viewDir_ * distance_;
    return glm::length(position - centre_);
}

Camera CameraController::camera(int width, int height) const {
    CameraSpec spec;
    spec.distance = distance_;
    spec.viewDir = viewDir_;
    spec.up = up_;
    spec.fovYDegrees = fovY_;
    Camera c = makeCamera(*scene_, spec, width, height);
    c.position += pan_;
    c.target += pan_;
    // Semantic levels follow the camera's distance to the scene centre, not to the pan target.
    c.distance = glm::length(c.position - centre_);
    return c;
}

} // namespace semshade::studio
