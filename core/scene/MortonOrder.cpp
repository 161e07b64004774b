// Morton (Z-order) sorting of points (MortonOrder.hpp).
#include "scene/MortonOrder.hpp"

#include <algorithm>
#include <limits>
#include <utility>

namespace semshade {
namespace {

// 10 bits spread to every third bit.
uint32_t spreadBits(uint32_t v) {
    v &= 0x3ffu;
    v = (v | (v << 16)) & 0x030000ffu;
    v = (v | (v << 8)) & 0x0300f00fu;
    v = (v | (v << 4)) & 0x030c30c3u;
    v = (v | (v << 2)) & 0x09249249u;
    return v;
}

} // namespace

std::vector<uint32_t> mortonOrder(const std::vector<glm::vec4>& points) {
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (const auto& p : points) {
        lo = glm::min(lo, glm::vec3(p));
        hi = glm::max(hi, glm::vec3(p));
    }
    const glm::vec3 span = glm::max(hi - lo, glm::vec3(1e-6f));
    std::vector<std::pair<uint32_t, uint32_t>> keyed(points.size());
    for (uint32_t i = 0; i < points.size(); ++i) {
        const glm::vec3 q = glm::clamp((glm::vec3(points[i]) - lo) / span, 0.0f, 1.0f) * 1023.0f;
        keyed[i] = {
            spreadBits(uint32_t(q.x)) | spreadBits(uint32_t(q.y)) << 1 | spreadBits(uint32_t(q.z)) << 2, i};
    }
    std::sort(keyed.begin(), keyed.end()); // (code, index): ties in index order
    std::vector<uint32_t> order(points.size());
    for (size_t r = 0; r < keyed.size(); ++r)
        order[r] = keyed[r].second;
    return order;
}

} // namespace semshade
