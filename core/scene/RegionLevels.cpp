// Semantic level selection, region ids per level and region-flag inheritance (RegionLevels.hpp).
#include "scene/RegionLevels.hpp"

#include "shared/frame_layout.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

namespace semshade {

RegionLevels::RegionLevels(const Scene& scene, const Settings& s) : scene_(scene), depth_(scene.maxDepth()) {
    if (s.levels.empty()) {
        for (int l = 0; l <= depth_ + 2; ++l)
            levels_.push_back(l);
    } else {
        for (int l : s.levels) {
            if (l < 0 || l > depth_ + 2)
                throw std::invalid_argument("levels.list: level " + std::to_string(l) + " is outside 0.." +
                                            std::to_string(depth_ + 2) + " for this scene (" +
                                            std::to_string(depth_ + 1) +
                                            " compartment depths, molecules, atoms)");
            levels_.push_back(l);
        }
    }
    const int n = int(levels_.size());
    if (s.thresholds.empty()) {
        // Derived from the scene: the first level holds until the camera is 3 scene radii
        // away, then each further level arrives at a distance 2.5 times closer.
        const double r = std::max(scene.bounds().radius(), 1.0);
        for (int i = 0; i < n; ++i)
            thresholds_.push_back(float(3.0 * r / std::pow(2.5, i)));
    } else {
        if (int(s.thresholds.size()) != n)
            throw std::invalid_argument("levels.thresholds: " + std::to_string(s.thresholds.size()) +
                                        " distances for " + std::to_string(n) +
                                        " levels (need one per level)");
        for (int i = 1; i < n; ++i)
            if (!(s.thresholds[i] < s.thresholds[i - 1]))
                throw std::invalid_argument("levels.thresholds[" + std::to_string(i) +
                                            "]: distances must be strictly descending");
        thresholds_ = s.thresholds;
    }
}

std::string RegionLevels::levelName(int level) const {
    if (level == depth_ + 1) return "molecules";
    if (level == depth_ + 2) return "atoms";
    return "compartment depth " + std::to_string(level);
}

LevelSelection RegionLevels::select(double d) const {
    LevelSelection sel;
    const int n = int(levels_.size());
    int i = 0;
    if (d >= thresholds_[0]) {
        i = 0;
        sel.t = 0.0f;
        sel.indexK = sel.indexK1 = 0;
    } else if (d <= thresholds_[n - 1]) {
        sel.indexK = sel.indexK1 = n - 1;
        sel.t = 0.0f;
    } else {
        while (i + 1 < n && d < thresholds_[i + 1])
            ++i;
        // thresholds_[i] > d > thresholds_[i+1] (d == thresholds_[i+1] ends at t = 1).
        const double t = (thresholds_[i] - d) / (double(thresholds_[i]) - thresholds_[i + 1]);
        sel.indexK = i;
        sel.indexK1 = i + 1;
        sel.t = float(std::clamp(t, 0.0, 1.0));
    }
    // A blend that ended exactly at one level is that level alone: one region set, not two.
    if (sel.t == 1.0f) {
        sel.indexK = sel.indexK1;
        sel.t = 0.0f;
    }
    if (sel.t == 0.0f) sel.indexK1 = sel.indexK;
    sel.levelK = levels_[sel.indexK];
    sel.levelK1 = levels_[sel.indexK1];
    return sel;
}

uint32_t RegionLevels::instanceRegion(int level, uint32_t instance) const {
    if (level >= depth_ + 2) return kAtomLevel;
    if (level == depth_ + 1) return uint32_t(scene_.nodes.size()) + 1 + instance;
    return uint32_t(scene_.ancestorAtDepth(int(scene_.instances[instance].node), level)) + 1;
}

std::vector<uint32_t> resolveRegionFlags(const Scene& scene, const Settings& s,
                                         std::vector<std::string>* unknownPaths) {
    std::vector<RegionFlagOverrides> own(scene.nodes.size());
    // Paths once, not per entry: a preset may hold 300,000 region entries.
    std::unordered_map<std::string, int> nodeOf;
    for (int i = 0; i < int(scene.nodes.size()); ++i)
        nodeOf.emplace(scene.path(i), i);
    for (const auto& [path, flags] : s.regionFlags) {
        const auto it = nodeOf.find(path);
        const int node = it == nodeOf.end() ? -1 : it->second;
        if (node < 0) {
            if (unknownPaths) unknownPaths->push_back(path);
            continue;
        }
        own[node] = flags;
    }
    std::vector<uint32_t> resolved(scene.nodes.size(), 0);
    // Nodes are stored parents first (addNode takes an existing parent), so one pass suffices.
    for (size_t i = 0; i < scene.nodes.size(); ++i) {
        const int parent = scene.nodes[i].parent;
        const uint32_t inherited = parent < 0 ? kAllRegionFlags : resolved[parent];
        uint32_t bits = 0;
        for (const RegionFlagInfo& f : kRegionFlagInfo) {
            const std::optional<bool>& v = own[i].*f.field;
            bits |= v ? (*v ? f.bit : 0u) : (inherited & f.bit);
        }
        resolved[i] = bits;
    }
    return resolved;
}

} // namespace semshade
