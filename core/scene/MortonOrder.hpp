// Spatially coherent order of points: Morton (Z-order) codes of their positions quantized to
// 10 bits per axis over their bounding box. Runs of consecutive points are compact clusters,
// which the k-means start and the G-buffer's 16-atom chunks both rely on.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

namespace semshade {

/// Indices of `points` (xyz; w ignored) in Morton order; equal codes keep index order.
std::vector<uint32_t> mortonOrder(const std::vector<glm::vec4>& points);

} // namespace semshade
