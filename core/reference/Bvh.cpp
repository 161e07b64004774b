// Bounding-volume hierarchy build and ray-box entry test for the reference tracer (Bvh.hpp).
#include "reference/Bvh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace semshade {

double Bvh::entry(const BvhNode& n, const glm::dvec3& o, const glm::dvec3& inv, double tMax) {
    double t0 = 0.0, t1 = tMax;
    for (int a = 0; a < 3; ++a) {
        // inv may be ±inf for an axis-parallel ray: the products are then ±inf (or NaN when the
        // origin lies exactly on the slab plane; fmin/fmax drop NaN, keeping the other bound).
        const double ta = (double(n.lo[a]) - o[a]) * inv[a], tb = (double(n.hi[a]) - o[a]) * inv[a];
        t0 = std::fmax(t0, std::fmin(ta, tb));
        t1 = std::fmin(t1, std::fmax(ta, tb));
    }
    return t0 <= t1 ? t0 : std::numeric_limits<double>::quiet_NaN();
}

void Bvh::build(const std::vector<glm::vec3>& lo, const std::vector<glm::vec3>& hi, uint32_t leafSize) {
    nodes_.clear();
    order_.resize(lo.size());
    std::iota(order_.begin(), order_.end(), 0u);
    if (lo.empty()) return;
    std::vector<glm::vec3> centre(lo.size());
    for (size_t i = 0; i < lo.size(); ++i)
        centre[i] = 0.5f * (lo[i] + hi[i]);
    nodes_.reserve(2 * (lo.size() / std::max(1u, leafSize) + 1));
    nodes_.emplace_back();
    buildRange(0, uint32_t(lo.size()), std::max(1u, leafSize), centre, lo, hi, 0, 0);
}

uint32_t Bvh::buildRange(uint32_t first, uint32_t last, uint32_t leafSize,
                         const std::vector<glm::vec3>& centre, const std::vector<glm::vec3>& lo,
                         const std::vector<glm::vec3>& hi, uint32_t nodeIndex, int depth) {
    glm::vec3 blo(std::numeric_limits<float>::max()), bhi(-std::numeric_limits<float>::max());
    glm::vec3 clo = blo, chi = bhi;
    for (uint32_t k = first; k < last; ++k) {
        const uint32_t i = order_[k];
        blo = glm::min(blo, lo[i]);
        bhi = glm::max(bhi, hi[i]);
        clo = glm::min(clo, centre[i]);
        chi = glm::max(chi, centre[i]);
    }
    // Widen by a relative margin: the double-precision queries compare against float bounds.
    const glm::vec3 pad = 1e-6f * (glm::abs(blo) + glm::abs(bhi)) + 1e-30f;
    nodes_[nodeIndex].lo = blo - pad;
    nodes_[nodeIndex].hi = bhi + pad;
    const uint32_t n = last - first;
    // Median splits halve the range: depth stays below log2(n) + 1, far under the 64-entry stacks.
    if (n <= leafSize || depth > 60) {
        nodes_[nodeIndex].start = first;
        nodes_[nodeIndex].count = n;
        return nodeIndex;
    }
    const glm::vec3 ext = chi - clo;
    const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
    const uint32_t mid = first + n / 2;
    std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + last,
                     [&](uint32_t a, uint32_t b) { return centre[a][axis] < centre[b][axis]; });
    const uint32_t left = uint32_t(nodes_.size());
    nodes_.emplace_back();
    nodes_.emplace_back();
    nodes_[nodeIndex].start = left;
    nodes_[nodeIndex].count = 0;
    buildRange(first, mid, leafSize, centre, lo, hi, left, depth + 1);
    buildRange(mid, last, leafSize, centre, lo, hi, left + 1, depth + 1);
    return nodeIndex;
}

} // namespace semshade
