// Semantic level selection, region ids per level and region-flag inheritance (RegionLevels.hpp).
#include "scene/RegionLevels.hpp"

#include "render/Camera.hpp"
#include "shared/frame_layout.h"
#include "shared/regions.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

namespace semshade {

RegionLevels::RegionLevels(const Scene& scene, const Settings& s)
    : scene_(scene), depth_(scene.maxDepth()), residueLevel_(scene.hasResidues() ? depth_ + 2 : -1),
      atomLevel_(scene.hasResidues() ? depth_ + 3 : depth_ + 2) {
    countRegions(resolveRegionFlags(scene, s));
    if (s.levels.empty()) {
        // A level with one region occludes nothing: derived levels leave it out.
        for (int l = 0; l <= atomLevel_; ++l)
            if (regionCounts_[size_t(l)] > 1) levels_.push_back(l);
        if (levels_.empty()) // one region at every level (one sphere): nothing to leave out for
            for (int l = 0; l <= atomLevel_; ++l)
                levels_.push_back(l);
    } else {
        for (int l : s.levels) {
            if (l < 0 || l > atomLevel_)
                throw std::invalid_argument("levels.list: level " + std::to_string(l) + " is outside 0.." +
                                            std::to_string(atomLevel_) + " for this scene (" +
                                            std::to_string(depth_ + 1) + " compartment depths, molecules, " +
                                            (residueLevel_ >= 0 ? "residues, " : "") + "atoms)");
            levels_.push_back(l);
        }
    }
    const int n = int(levels_.size());
    if (s.thresholds.empty()) {
        // Derived from the scene: the first level holds until the camera is 3 scene radii
        // away, then each further level arrives at a distance 2.5 times closer. A scene that
        // names its framing level (structure files: the chains) has that level alone at the
        // default framing distance (CameraSpec{}, 16:9), the finer ones 2.5 times closer each
        // and the coarser ones when zooming out.
        const double r = std::max(scene.bounds().radius(), 1.0);
        int anchor = 0;
        double anchorDistance = 3.0 * r;
        if (scene.framingLevel >= 0 && s.levels.empty()) {
            while (anchor + 1 < n && levels_[size_t(anchor)] < scene.framingLevel)
                ++anchor;
            anchorDistance = std::max(framingDistance(scene, CameraSpec{}, 16.0 / 9.0), 1.0);
        }
        for (int i = 0; i < n; ++i)
            thresholds_.push_back(float(anchorDistance / std::pow(2.5, i - anchor)));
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

void RegionLevels::countRegions(const std::vector<uint32_t>& nodeFlags) {
    regionCounts_.assign(size_t(atomLevel_) + 1, 0);
    std::vector<uint32_t> residuesOf(scene_.templates.size(), 1);
    for (size_t t = 0; t < scene_.templates.size(); ++t)
        for (uint32_t r : scene_.templates[t].residueOfAtom)
            residuesOf[t] = std::max(residuesOf[t], r + 1);
    std::vector<std::vector<char>> seen(size_t(depth_) + 1, std::vector<char>(scene_.nodes.size(), 0));
    for (const Instance& inst : scene_.instances) {
        const size_t atoms = scene_.templates[inst.templateIndex].atoms.size();
        if (atoms == 0 || !(nodeFlags[inst.node] & SEMSHADE_FLAG_VISIBLE)) continue;
        for (int l = 0; l <= depth_; ++l) {
            const int node = scene_.ancestorAtDepth(int(inst.node), l);
            if (!seen[size_t(l)][size_t(node)]) regionCounts_[size_t(l)]++;
            seen[size_t(l)][size_t(node)] = 1;
        }
        regionCounts_[size_t(depth_) + 1]++;
        if (residueLevel_ >= 0) regionCounts_[size_t(residueLevel_)] += residuesOf[inst.templateIndex];
        regionCounts_[size_t(atomLevel_)] += atoms;
    }
}

std::string RegionLevels::levelName(int level) const {
    if (level >= 0 && size_t(level) < scene_.levelNames.size() &&
        int(scene_.levelNames.size()) == levelCount())
        return scene_.levelNames[size_t(level)];
    if (level == depth_ + 1) return "molecules";
    if (level == residueLevel_) return "residues";
    if (level == atomLevel_) return "atoms";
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
    // "Exactly" within float rounding where the scene frames at a level of its own: a
    // structure's default camera stands at its framing distance, which the float threshold of
    // that level holds to ~1e-7. (Other scenes keep the blends they always had.)
    if (scene_.framingLevel >= 0 && sel.t > 0.0f && sel.t < 1e-5f) sel.t = 0.0f;
    if (scene_.framingLevel >= 0 && sel.t < 1.0f && sel.t > 1.0f - 1e-5f) sel.t = 1.0f;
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
    if (level >= atomLevel_) return kAtomLevel;
    if (level == residueLevel_) return kResidueLevel;
    if (level == depth_ + 1) return uint32_t(scene_.nodes.size()) + 1 + instance;
    return uint32_t(scene_.ancestorAtDepth(int(scene_.instances[instance].node), level)) + 1;
}

uint32_t RegionLevels::atomRegion(const Scene& scene, uint32_t region, uint32_t instance, uint32_t atom) {
    if (region == kAtomLevel) return semshade_atom_region(instance, atom);
    if (region != kResidueLevel) return region;
    const auto& residues = scene.templates[scene.instances[instance].templateIndex].residueOfAtom;
    return semshade_residue_region(instance, atom < residues.size() ? residues[atom] : 0u);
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
