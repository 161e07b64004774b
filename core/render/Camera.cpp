// Camera construction and framing distance (Camera.hpp).
#include "render/Camera.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace semshade {

glm::dmat3 Camera::viewRotation() const {
    // glm is column-major: build the transpose of [right up forward] as columns.
    return glm::transpose(glm::dmat3(right, up, forward));
}

namespace {

/// Spheres whose projection the framed view must hold: every atom of a structure-sized scene,
/// else each molecule's bounding sphere (a packed recipe's millions of atoms add nothing).
template <class Visit> void visitFramingSpheres(const Scene& scene, Visit&& visit) {
    const bool atoms = scene.atomCount() <= 4'000'000;
    for (const Instance& inst : scene.instances) {
        const MoleculeTemplate& t = scene.templates[inst.templateIndex];
        if (t.atoms.empty()) continue;
        if (!atoms) {
            visit(inst.position + inst.rotation * glm::dvec3(t.boundsCentre), double(t.boundsRadius));
            continue;
        }
        for (const glm::vec4& a : t.atoms)
            visit(inst.position + inst.rotation * glm::dvec3(glm::vec3(a)), double(a.w));
    }
}

/// Distance from the scene centre at which every framing sphere projects inside the view, less
/// a margin of kFramingMargin of the half-extent on each side (perspective).
constexpr double kFramingMargin = 0.08;
double projectedFramingDistance(const Scene& scene, const glm::dvec3& right, const glm::dvec3& up,
                                const glm::dvec3& forward, double tanX, double tanY) {
    tanX *= 1.0 - kFramingMargin;
    tanY *= 1.0 - kFramingMargin;
    const double secX = std::sqrt(1.0 + tanX * tanX), secY = std::sqrt(1.0 + tanY * tanY);
    const glm::dvec3 centre = scene.centre();
    double d = 0.0;
    visitFramingSpheres(scene, [&](const glm::dvec3& p, double r) {
        const glm::dvec3 q = p - centre;
        const double x = std::abs(glm::dot(q, right)), y = std::abs(glm::dot(q, up)),
                     z = glm::dot(q, forward);
        // The sphere is inside the half-space |x| <= (z + d) tanX once d >= (|x| + r secX) / tanX - z.
        d = std::max({d, (x + r * secX) / tanX - z, (y + r * secY) / tanY - z, r - z});
    });
    return d;
}

} // namespace

double framingDistance(const Scene& scene, const CameraSpec& spec, double aspect) {
    const double radius = std::max(scene.bounds().radius(), 1e-3);
    if (spec.orthoHeight) return 3.0 * radius; // outside the scene; ortho scale is separate
    const double halfY = 0.5 * glm::radians(spec.fovYDegrees);
    const double halfX = std::atan(std::tan(halfY) * aspect);
    if (scene.frameProjectedBounds && glm::length(spec.viewDir) > 0.0 && glm::length(spec.up) > 0.0) {
        const glm::dvec3 forward = glm::normalize(spec.viewDir);
        const glm::dvec3 right = glm::cross(forward, glm::normalize(spec.up));
        if (glm::length(right) >= 1e-6) {
            const glm::dvec3 r = glm::normalize(right);
            const double d = projectedFramingDistance(scene, r, glm::cross(r, forward), forward,
                                                      std::tan(halfX), std::tan(halfY));
            if (d > 0.0 && std::isfinite(d)) return d;
        }
    }
    return 1.05 * radius / std::sin(std::min(halfX, halfY));
}

Camera makeCamera(const Scene& scene, const CameraSpec& spec, int width, int height) {
    if (width <= 0 || height <= 0) throw std::invalid_argument("image size must be positive");
    const double len = glm::length(spec.viewDir);
    if (!(len > 0.0) || !std::isfinite(len))
        throw std::invalid_argument("--view-dir must be a non-zero vector");
    if (!(glm::length(spec.up) > 0.0)) throw std::invalid_argument("--up must be a non-zero vector");
    if (!spec.orthoHeight && !(spec.fovYDegrees > 0.0 && spec.fovYDegrees < 179.0))
        throw std::invalid_argument("--fov must lie in (0, 179) degrees");
    if (spec.orthoHeight && !(*spec.orthoHeight > 0.0 && std::isfinite(*spec.orthoHeight)))
        throw std::invalid_argument("--ortho height must be positive");
    if (spec.distance && !(*spec.distance >= 0.0 && std::isfinite(*spec.distance)))
        throw std::invalid_argument("--distance must be finite and >= 0");

    Camera c;
    c.aspect = double(width) / double(height);
    c.forward = spec.viewDir / len;
    const glm::dvec3 upIn = glm::normalize(spec.up);
    const glm::dvec3 right = glm::cross(c.forward, upIn);
    if (glm::length(right) < 1e-6) throw std::invalid_argument("--up must not be parallel to --view-dir");
    // Screen x to the right with y up while looking along forward: right = forward × up.
    c.right = glm::normalize(right);
    c.up = glm::cross(c.right, c.forward);
    c.target = scene.centre();
    c.distance = spec.distance ? *spec.distance : framingDistance(scene, spec, c.aspect);
    c.position = c.target - c.forward * c.distance;
    if (spec.orthoHeight) {
        c.orthographic = true;
        c.orthoHalfHeight = 0.5 * *spec.orthoHeight;
        c.nearClip = 0.0;
    } else {
        c.tanHalfFovY = std::tan(0.5 * glm::radians(spec.fovYDegrees));
        // Fixed, small near plane: molecular scenes are viewed from inside crowded volumes,
        // and depth is stored linearly, so a small near costs no precision.
        c.nearClip = 0.1;
    }
    return c;
}

} // namespace semshade
