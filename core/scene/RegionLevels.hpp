// Semantic levels (docs/ARCHITECTURE.md, "Semantic levels"; the paper's §3 after Labels on
// Levels): which hierarchy level partitions the screen into regions, chosen by the camera's
// distance to the scene centre (not per-object distance, Fig. 2b), with a blend t between two
// levels so zooming never pops. Level numbers: 0..D compartment depths, D+1 molecules, D+2 atoms;
// scenes whose templates have residues (structure files) have D+2 residues and D+3 atoms.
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
    /// differs from the level count, or a level number is outside 0..atomLevel().
    /// Derived levels (no levels.list) leave out every level with one visible region, which
    /// could occlude nothing (unless every level has one region: then all stay).
    RegionLevels(const Scene& scene, const Settings& settings);

    const std::vector<int>& levels() const { return levels_; }
    const std::vector<float>& thresholds() const { return thresholds_; }
    int moleculeLevel() const { return depth_ + 1; }
    int residueLevel() const { return residueLevel_; } ///< -1 where the scene has no residues
    int atomLevel() const { return atomLevel_; }
    int levelCount() const { return atomLevel_ + 1; } ///< every level the scene has
    std::string levelName(int level) const;
    /// Regions of `level` among the visible molecules (whole scene, not one view).
    uint64_t regionCount(int level) const { return regionCounts_.at(size_t(level)); }

    /// Above thresholds[0]: the first level alone; between thresholds[i] and [i+1]: levels i
    /// and i+1 blended linearly in distance; below the last: the last level alone.
    LevelSelection select(double cameraDistance) const;

    /// Full region id of an instance at a compartment or molecule level (never 0); the atom
    /// level returns kAtomLevel (the kernel hashes instance and atom), the residue level
    /// kResidueLevel (the kernel hashes instance and the atom's residue).
    uint32_t instanceRegion(int level, uint32_t instance) const;
    static constexpr uint32_t kAtomLevel = SEMSHADE_ATOM_LEVEL;
    static constexpr uint32_t kResidueLevel = SEMSHADE_RESIDUE_LEVEL;
    static bool perAtom(uint32_t region) { return region == kAtomLevel || region == kResidueLevel; }
    /// The full id of atom `atom` of `instance` for an instanceRegion() value `region` (the
    /// host's copy of label_regions.cl).
    static uint32_t atomRegion(const Scene& scene, uint32_t region, uint32_t instance, uint32_t atom);

  private:
    void countRegions(const std::vector<uint32_t>& nodeFlags);
    const Scene& scene_;
    int depth_ = 0;
    int residueLevel_ = -1, atomLevel_ = 0;
    std::vector<uint64_t> regionCounts_;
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
