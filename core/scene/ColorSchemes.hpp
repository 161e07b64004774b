// Colour schemes (README "Colour schemes"): what colour each atom's albedo gets, from
// Settings::colorScheme, color.uniform and the per-region colours of a preset's "regions".
//
//   scene       the colours the scene carries (templates' per-atom colours, instance colours)
//   hierarchy   a pastel per compartment holding molecules (palette::pastels, in node order)
//   chain       a categorical colour per molecule template (a structure file's chain)
//   entity      a categorical colour per depth-1 compartment (a structure file's entity)
//   element     Jmol CPK colours by element; residue: by residue class (per template atom)
//   uniform     color.uniform everywhere
//   multiscale  per frame, from the levels in view (MultiscaleColors.hpp)
//
// A region colour replaces the scheme's colour for every molecule of its compartment and of
// every descendant that sets none of its own (inherited by path, as region flags are); under
// the multiscale scheme it is the colour the compartment's children are derived from.
#pragma once

#include "preset/Settings.hpp"
#include "scene/Scene.hpp"

#include <optional>
#include <string>
#include <vector>

namespace semshade {

/// The colours the G-buffer draws with.
struct SceneColors {
    /// Per instance (alpha 255), or empty: each instance's own Instance::color.
    std::vector<PackedColor> instanceColors;
    /// Per template, per atom, or empty: the templates' own colours.
    std::vector<std::vector<PackedColor>> atomColors;
    bool operator==(const SceneColors&) const = default;
};

/// Per node: its region colour after inheritance (own, else its parent's), or nullopt. Paths
/// naming no node are listed in `unknownPaths`.
std::vector<std::optional<PackedColor>> resolveRegionColors(const Scene& scene, const Settings& settings,
                                                            std::vector<std::string>* unknownPaths = nullptr);

/// The colours of a scheme other than multiscale (which gives no per-instance colours here,
/// only the region colours' ones, and is completed per frame by MultiscaleColors).
SceneColors assignColors(const Scene& scene, const Settings& settings,
                         const std::vector<std::optional<PackedColor>>& regionColors);

/// One template's per-atom colours under the element or residue scheme.
std::vector<PackedColor> templateAtomColors(const MoleculeTemplate& t, ColorScheme scheme);

} // namespace semshade
