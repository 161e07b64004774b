// Semantic levels (docs/ARCHITECTURE.md, "Semantic levels"; the paper's §3 after Labels on
// Levels): which hierarchy level partitions the screen into regions, chosen by the camera's
// distance to the scene centre (not per-object distance, Fig. 2b), with a blend t between two
// levels so zooming never pops. Level numbers: 0..D compartment depths, D+1 molecules, D+2 atoms.
#pragma once

#include "preset/Settings.hpp"
#include "scene/Scene.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace semshade {

struct LevelSelection {
    int indexK = 0, indexK1 = 0; ///< positions in RegionLevels::levels()
    int levelK = 0, levelK1 = 0; ///< level numbers
    float t = 0.0f;              ///< 0 → level k only; 1 → level k+1 only
    bool twoLevels() const { return t > 0.0f && t < 1.0f; }
};

class RegionLevels {
  public:
    /// Throws std::invalid_argument when thresholds are not strictly descending, their count
    /// differs from the level count, or a level number is outside 0..D+2.
    RegionLevels(const Scene& scene, const Settings& settings);

    const std::vector<int>& levels() const { return levels_; }
    const std::vector<float>& thresholds() const { return thresholds_; }
    int moleculeLevel() const { return depth_ + 1; }
    int atomLevel() const { return depth_ + 2; }
    std::string levelName(int level) const;

    /// Above thresholds[0]: the first level alone; between thresholds[i] and [i+1]: levels i
    /// and i+1 blended linearly in distance; below the last: the last level alone.
    LevelSelection select(double cameraDistance) const;

    /// Full region id of an instance at a compartment or molecule level (never 0); the atom
    /// level returns kAtomLevel (the kernel hashes instance and atom).
    uint32_t instanceRegion(int level, uint32_t instance) const;
    static constexpr uint32_t kAtomLevel = SEMSHADE_ATOM_LEVEL;

  private:
    const Scene& scene_;
    int depth_ = 0;
    std::vector<int> levels_;
    std::vector<float> thresholds_;
};

/// Every SEMSHADE_FLAG_* bit: the top-level default (cast, receive, visible).
constexpr uint32_t kAllRegionFlags = SEMSHADE_ALL_REGION_FLAGS;

/// SEMSHADE_FLAG_* of every hierarchy node after inheritance (unset → parent's; top-level
/// defaults: everything on, visible included). Paths naming no node are returned in `unknownPaths`.
std::vector<uint32_t> resolveRegionFlags(const Scene& scene, const Settings& settings,
                                         std::vector<std::string>* unknownPaths = nullptr);

} // namespace semshade
