// Checking a Settings value as a whole before it becomes current: every table parameter
// within its range (the same limits a preset or a CLI flag must meet), directions non-zero,
// threshold lists strictly descending, and the semantic levels fitting the scene.
#pragma once

#include "preset/Settings.hpp"
#include "scene/RegionLevels.hpp"
#include "scene/Scene.hpp"

#include <memory>

namespace semshade {

/// Throws std::invalid_argument naming the first offending parameter ("occlusion.samples:
/// 300 is outside [0, 256]"). Checks the values directly: nothing is printed and parsed back.
void validateParameters(const Settings& settings);

/// validateParameters, then the levels and thresholds exactly as the Renderer takes them;
/// returns those levels (so a caller that adopts the settings need not build them twice).
std::unique_ptr<RegionLevels> validateSettings(const Scene& scene, const Settings& settings);

} // namespace semshade
