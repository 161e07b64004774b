// The studio's region-flag logic without any UI: reading a node's own and inherited flags,
// setting or clearing one (the hierarchy checkboxes), and finding which compartment a
// viewport pixel belongs to at the active semantic level (paint mode).
#pragma once

#include "io/Image.hpp"
#include "preset/Settings.hpp"
#include "scene/Scene.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace semshade::studio {

// The flags, their keys, labels and bits: SEMSHADE_REGION_FLAGS in kernels/shared/schema.h.
using semshade::kRegionFlags;
using semshade::RegionFlag;

/// The preset key ("casts_occlusion", ..., "visible").
inline const char* flagKey(RegionFlag f) {
    return regionFlagInfo(f).key.data();
}
/// UI label ("casts occlusion", ...).
inline const char* flagLabel(RegionFlag f) {
    return regionFlagInfo(f).label.data();
}
/// SEMSHADE_FLAG_* bit of the flag.
inline uint32_t flagBit(RegionFlag f) {
    return regionFlagInfo(f).bit;
}

inline std::optional<bool>& flagField(RegionFlagOverrides& o, RegionFlag f) {
    return o.*regionFlagInfo(f).field;
}
inline std::optional<bool> flagField(const RegionFlagOverrides& o, RegionFlag f) {
    return o.*regionFlagInfo(f).field;
}

/// The value set on this node's path itself (nullopt: inherited).
std::optional<bool> ownFlag(const Settings& s, const std::string& path, RegionFlag f);
/// Sets the flag on `path` (nullopt: back to inherit); drops entries left empty.
/// Returns whether anything changed.
bool setOwnFlag(Settings& s, const std::string& path, RegionFlag f, std::optional<bool> value);

/// Flags of every node after inheritance, as resolveRegionFlags computes them for the renderer.
struct ResolvedFlags {
    std::vector<uint32_t> bits;
    bool get(int node, RegionFlag f) const { return (bits[size_t(node)] & flagBit(f)) != 0; }
};
ResolvedFlags resolveFlags(const Scene& scene, const Settings& s);

/// Instances held by each node and its descendants (for the hierarchy's counts).
std::vector<size_t> instancesPerNode(const Scene& scene, bool includeDescendants);

/// The compartment a paint stroke edits for an instance at semantic level `level`: the
/// ancestor of the instance's compartment at depth min(level, its depth). At the molecule and
/// atom levels this is the instance's own compartment.
int paintNode(const Scene& scene, uint32_t instance, int level);

/// Instance under pixel (x, y) of an "id" image (instance, atom), or nullopt on background or
/// outside the image.
std::optional<uint32_t> instanceAt(const io::Image& id, int x, int y);

/// Distinct paint nodes under a round brush of `radius` pixels centred at (cx, cy), in order of
/// first appearance (row-major).
std::vector<int> nodesUnderBrush(const Scene& scene, const io::Image& id, int level, int cx, int cy,
                                 int radius);

/// Per pixel: the paint node at `level` (-1 on background), for highlighting the hovered region.
std::vector<int> paintNodeImage(const Scene& scene, const io::Image& id, int level);

} // namespace semshade::studio
