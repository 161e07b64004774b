// Bounding-volume hierarchy over axis-aligned boxes, for the object-space reference tracer
// (ReferenceTracer): one per molecule template over its atoms (template-local, built once) and
// one over the instances' bounding spheres (view space, rebuilt per camera). Host only, double
// precision queries over float boxes (boxes are widened by one float ulp-ish margin so a
// conservative test never misses a primitive it should visit).
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

namespace semshade {

struct BvhNode {
    glm::vec3 lo, hi;
    uint32_t start = 0; ///< leaf: first entry of `order`; inner: index of the left child (right = start + 1)
    uint32_t count = 0; ///< leaf: primitives; 0 for inner nodes
};

class Bvh {
  public:
    /// Builds over primitive boxes [lo[i], hi[i]]: object-median splits along the longest axis of
    /// the centroid bounds, leaves of at most `leafSize` primitives.
    void build(const std::vector<glm::vec3>& lo, const std::vector<glm::vec3>& hi, uint32_t leafSize = 4);

    const std::vector<BvhNode>& nodes() const { return nodes_; }
    const std::vector<uint32_t>& order() const { return order_; } ///< primitive index of leaf entry k
    bool empty() const { return nodes_.empty(); }
    size_t bytes() const { return nodes_.size() * sizeof(BvhNode) + order_.size() * sizeof(uint32_t); }

    /// Calls leaf(primitive) for every primitive of every leaf whose bounds contain p (a superset
    /// of the primitives containing it: leaf tests its primitive); leaf returns false to stop.
    template <class Leaf> void visitPoint(const glm::dvec3& p, Leaf&& leaf) const {
        if (nodes_.empty()) return;
        uint32_t stack[64];
        int top = 0;
        stack[top++] = 0;
        while (top > 0) {
            const BvhNode& n = nodes_[stack[--top]];
            if (p.x < n.lo.x || p.y < n.lo.y || p.z < n.lo.z || p.x > n.hi.x || p.y > n.hi.y || p.z > n.hi.z)
                continue;
            if (n.count > 0) {
                for (uint32_t k = 0; k < n.count; ++k)
                    if (!leaf(order_[n.start + k])) return;
            } else {
                stack[top++] = n.start;
                stack[top++] = n.start + 1;
            }
        }
    }

    /// Calls leaf(primitive) for every primitive of every leaf whose bounds the ray o + t d,
    /// t in [0, tMax], overlaps (a superset, as visitPoint), nearer nodes first; leaf may lower
    /// tMax (closest hit) through the reference and returns false to stop.
    template <class Leaf>
    void visitRay(const glm::dvec3& o, const glm::dvec3& d, double& tMax, Leaf&& leaf) const {
        if (nodes_.empty()) return;
        const glm::dvec3 inv(1.0 / d.x, 1.0 / d.y, 1.0 / d.z);
        uint32_t stack[64];
        int top = 0;
        if (!(entry(nodes_[0], o, inv, tMax) <= tMax)) return;
        stack[top++] = 0;
        while (top > 0) {
            const BvhNode& n = nodes_[stack[--top]];
            if (!(entry(n, o, inv, tMax) <= tMax)) continue; // tMax may have shrunk since the push
            if (n.count > 0) {
                for (uint32_t k = 0; k < n.count; ++k)
                    if (!leaf(order_[n.start + k])) return;
                continue;
            }
            const double a = entry(nodes_[n.start], o, inv, tMax),
                         b = entry(nodes_[n.start + 1], o, inv, tMax);
            // Push the farther child first so the nearer one is visited next.
            const bool aFirst = a <= b;
            const double tFar = aFirst ? b : a, tNear = aFirst ? a : b;
            if (tFar <= tMax) stack[top++] = aFirst ? n.start + 1 : n.start;
            if (tNear <= tMax) stack[top++] = aFirst ? n.start : n.start + 1;
        }
    }

  private:
    /// Entry distance of the ray into the box (clamped to 0), or NaN when it misses [0, tMax]:
    /// NaN fails every `<= tMax` test, even against an infinite tMax (+inf would pass it).
    static double entry(const BvhNode& n, const glm::dvec3& o, const glm::dvec3& inv, double tMax);
    uint32_t buildRange(uint32_t first, uint32_t last, uint32_t leafSize,
                        const std::vector<glm::vec3>& centre, const std::vector<glm::vec3>& lo,
                        const std::vector<glm::vec3>& hi, uint32_t nodeIndex, int depth);

    std::vector<BvhNode> nodes_;
    std::vector<uint32_t> order_;
};

} // namespace semshade
