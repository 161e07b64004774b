// Colour schemes other than the per-frame multiscale one (ColorSchemes.hpp).
#include "scene/ColorSchemes.hpp"

#include "scene/ColorSpace.hpp"
#include "scene/Palettes.hpp"

#include <algorithm>
#include <unordered_map>

namespace semshade {
namespace {

/// Rank of each used key among the used keys, in key order (palette index of a node or template).
std::vector<size_t> ranks(std::vector<uint32_t> used, size_t keys) {
    std::sort(used.begin(), used.end());
    used.erase(std::unique(used.begin(), used.end()), used.end());
    std::vector<size_t> rank(keys, 0);
    for (size_t i = 0; i < used.size(); ++i)
        rank[used[i]] = i;
    return rank;
}

PackedColor cycle(std::span<const PackedColor> palette, size_t i) {
    return palette[i % palette.size()];
}

} // namespace

std::vector<std::optional<PackedColor>> resolveRegionColors(const Scene& scene, const Settings& s,
                                                            std::vector<std::string>* unknownPaths) {
    std::vector<std::optional<PackedColor>> own(scene.nodes.size());
    std::unordered_map<std::string, int> nodeOf;
    if (!s.regionColors.empty())
        for (int i = 0; i < int(scene.nodes.size()); ++i)
            nodeOf.emplace(scene.path(i), i);
    for (const auto& [path, rgb] : s.regionColors) {
        const auto it = nodeOf.find(path);
        if (it == nodeOf.end()) {
            if (unknownPaths) unknownPaths->push_back(path);
            continue;
        }
        own[size_t(it->second)] = color::packLinear({rgb[0], rgb[1], rgb[2]});
    }
    // Parents come before their children (Scene::addNode), so one pass inherits.
    for (size_t i = 0; i < scene.nodes.size(); ++i) {
        const int parent = scene.nodes[i].parent;
        if (!own[i] && parent >= 0) own[i] = own[size_t(parent)];
    }
    return own;
}

std::vector<PackedColor> templateAtomColors(const MoleculeTemplate& t, ColorScheme scheme) {
    std::vector<PackedColor> out(t.atoms.size());
    for (size_t a = 0; a < out.size(); ++a) {
        if (scheme == ColorScheme::Element)
            out[a] = palette::elementColor(a < t.elements.size() ? t.elements[a] : std::string());
        else
            out[a] = palette::residueClassColor(
                palette::residueClass(a < t.residueNames.size() ? t.residueNames[a] : std::string()));
    }
    return out;
}

SceneColors assignColors(const Scene& scene, const Settings& s,
                         const std::vector<std::optional<PackedColor>>& regionColors) {
    SceneColors out;
    const ColorScheme scheme = s.colorScheme;
    if (scheme == ColorScheme::Multiscale) return out; // every instance's colour comes per frame
    const size_t n = scene.instances.size();
    const bool anyRegion =
        std::any_of(regionColors.begin(), regionColors.end(), [](const auto& c) { return c; });
    if (scheme == ColorScheme::Element || scheme == ColorScheme::Residue)
        for (const MoleculeTemplate& t : scene.templates)
            out.atomColors.push_back(templateAtomColors(t, scheme));

    std::vector<uint32_t> key(n); // what picks the palette entry, per instance
    for (size_t i = 0; i < n; ++i) {
        const Instance& inst = scene.instances[i];
        key[i] = scheme == ColorScheme::Chain    ? inst.templateIndex
                 : scheme == ColorScheme::Entity ? uint32_t(scene.ancestorAtDepth(int(inst.node), 1))
                                                 : inst.node;
    }
    const bool perInstance =
        scheme == ColorScheme::Hierarchy || scheme == ColorScheme::Chain || scheme == ColorScheme::Entity;
    const std::vector<size_t> rank =
        perInstance ? ranks(key, scheme == ColorScheme::Chain ? scene.templates.size() : scene.nodes.size())
                    : std::vector<size_t>();
    const PackedColor uniform = color::packLinear({s.uniformColor[0], s.uniformColor[1], s.uniformColor[2]});
    if (!perInstance && scheme != ColorScheme::Uniform && !anyRegion) return out;
    out.instanceColors.resize(n);
    for (size_t i = 0; i < n; ++i) {
        const Instance& inst = scene.instances[i];
        PackedColor& c = out.instanceColors[i];
        if (const auto& region = regionColors[inst.node]) {
            c = *region;
            continue;
        }
        switch (scheme) {
        case ColorScheme::Hierarchy:
            c = cycle(palette::pastels(), rank[key[i]]);
            break;
        case ColorScheme::Chain:
        case ColorScheme::Entity:
            c = cycle(palette::categorical(), rank[key[i]]);
            break;
        case ColorScheme::Uniform:
            c = uniform;
            break;
        default: // scene, element, residue and multiscale: the atoms' own colours (alpha 0)
            c = scheme == ColorScheme::Scene ? inst.color : 0u;
            break;
        }
    }
    return out;
}

} // namespace semshade
