// The studio's region-flag logic (RegionFlags.hpp): own and inherited flags, editing, the node under a pixel.
#include "RegionFlags.hpp"

#include "scene/RegionLevels.hpp"
#include "shared/frame_layout.h"
#include "shared/gbuffer_types.h"

#include <algorithm>

namespace semshade::studio {

std::optional<bool> ownFlag(const Settings& s, const std::string& path, RegionFlag f) {
    const auto it = s.regionFlags.find(path);
    return it == s.regionFlags.end() ? std::nullopt : flagField(it->second, f);
}

bool setOwnFlag(Settings& s, const std::string& path, RegionFlag f, std::optional<bool> value) {
    if (ownFlag(s, path, f) == value) return false;
    RegionFlagOverrides& o = s.regionFlags[path];
    flagField(o, f) = value;
    if (o.empty()) s.regionFlags.erase(path);
    return true;
}

ResolvedFlags resolveFlags(const Scene& scene, const Settings& s) {
    return {resolveRegionFlags(scene, s)};
}

std::vector<size_t> instancesPerNode(const Scene& scene, bool includeDescendants) {
    std::vector<size_t> n(scene.nodes.size(), 0);
    for (const Instance& inst : scene.instances)
        if (inst.node < n.size()) n[inst.node]++;
    if (includeDescendants)
        // Parents are stored before their children: accumulate from the back.
        for (size_t i = scene.nodes.size(); i-- > 0;)
            if (scene.nodes[i].parent >= 0) n[size_t(scene.nodes[i].parent)] += n[i];
    return n;
}

int paintNode(const Scene& scene, uint32_t instance, int level) {
    if (instance >= scene.instances.size()) return -1;
    return scene.ancestorAtDepth(int(scene.instances[instance].node), level);
}

std::optional<uint32_t> instanceAt(const io::Image& id, int x, int y) {
    if (!id.isUint || id.channelCount() < 1 || x < 0 || y < 0 || x >= id.width || y >= id.height)
        return std::nullopt;
    const uint32_t inst = id.uints[(size_t(y) * size_t(id.width) + size_t(x)) * size_t(id.channelCount())];
    if (inst == SEMSHADE_BACKGROUND) return std::nullopt;
    return inst;
}

std::vector<int> nodesUnderBrush(const Scene& scene, const io::Image& id, int level, int cx, int cy,
                                 int radius) {
    std::vector<int> nodes;
    radius = std::max(radius, 0);
    for (int y = cy - radius; y <= cy + radius; ++y)
        for (int x = cx - radius; x <= cx + radius; ++x) {
            if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > radius * radius) continue;
            const auto inst = instanceAt(id, x, y);
            if (!inst) continue;
            const int node = paintNode(scene, *inst, level);
            if (node >= 0 && std::find(nodes.begin(), nodes.end(), node) == nodes.end())
                nodes.push_back(node);
        }
    return nodes;
}

std::vector<int> paintNodeImage(const Scene& scene, const io::Image& id, int level) {
    std::vector<int> out(id.pixelCount(), -1);
    if (!id.isUint || id.channelCount() < 1) return out;
    // Instance → node once per instance, not per pixel.
    std::vector<int> nodeOf(scene.instances.size());
    for (size_t i = 0; i < scene.instances.size(); ++i)
        nodeOf[i] = paintNode(scene, uint32_t(i), level);
    const size_t stride = size_t(id.channelCount());
    for (size_t p = 0; p < out.size(); ++p) {
        const uint32_t inst = id.uints[p * stride];
        if (inst < nodeOf.size()) out[p] = nodeOf[inst];
    }
    return out;
}

} // namespace semshade::studio
