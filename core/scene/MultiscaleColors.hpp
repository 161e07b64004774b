// The multiscale colour scheme after Waldin et al., "Chameleon: Dynamic Color Mapping for
// Multi-Scale Structural Biology Models" (2016): hue is assigned at the coarsest level (each
// top-level compartment its own), and as the camera zooms and a level's regions split into
// their children, the children share their parent's hue and divide lightness and chroma among
// themselves in even Oklab steps. Colours follow the semantic levels (RegionLevels) and blend
// by the same t, linearly in Oklab, so colour and shading change together and never pop.
//
// A colour per region of every level number (RegionLevels' numbering):
//   level 0        top-level compartment: its own hue (or its region colour), L 0.62, C 0.15
//   level d ≤ D    a compartment at depth d: a step of its parent's colour among the parent's
//                  children (the parent's own molecules, if any, count as one more child);
//                  a compartment shallower than d keeps its colour from the level it split at
//   level D+1      a molecule: a step of its compartment's colour among the molecule types
//                  (templates) that compartment holds
//   level D+2      an atom: its molecule's colour with Oklab L, a, b scaled by elementScale()
//                  (applied per pixel in the G-buffer, weight atomWeight())
#pragma once

#include "scene/ColorSpace.hpp"
#include "scene/RegionLevels.hpp"

#include <optional>
#include <string_view>
#include <vector>

namespace semshade {

class MultiscaleColors {
  public:
    /// `regionColors`: resolveRegionColors()'s per-node colours (set ones seed their subtree).
    MultiscaleColors(const Scene& scene, const std::vector<std::optional<PackedColor>>& regionColors);

    /// Colour of instance i's region at level number `level` (0..D+1; D+2 gives the molecule's,
    /// before the per-atom scale).
    color::Oklch regionColor(int level, uint32_t instance) const;

    /// Packed colour per instance for a level selection: regionColor of levels k and k+1
    /// mixed by t in Oklab. The atom level's per-atom part is left to the G-buffer.
    void instanceColors(const LevelSelection& sel, std::vector<PackedColor>& out);

    /// Weight of the atom level in a selection: t when k+1 is the atom level, 1 when k is.
    static float atomWeight(const LevelSelection& sel, int atomLevel);
    /// Factor on Oklab L, a and b of an atom of this element relative to its molecule (the
    /// atom level's children: carbon as the molecule, N and O darker, S, P and H lighter).
    static float elementScale(std::string_view element);

    /// The i-th of n children of a parent coloured `parent`: the parent's hue, lightness
    /// spread evenly over a span that grows with n, chroma falling toward the light end.
    static color::Oklch childColor(const color::Oklch& parent, int i, int n);
    /// Top-level compartment number i (0-based, in node order).
    static color::Oklch rootColor(int i);

  private:
    /// Colour class of an instance at a level: 2·node (a compartment at its own depth),
    /// 2·node + 1 (its own molecules deeper down), 2·nodes + molecule type.
    uint32_t classOf(int level, uint32_t instance) const;
    const color::Oklch& colorOfClass(uint32_t c) const;

    const Scene& scene_;
    int depth_ = 0;
    std::vector<color::Oklch> own_;       ///< per node: its colour at its own depth
    std::vector<color::Oklch> self_;      ///< per node: its own molecules' colour deeper down
    std::vector<uint32_t> moleculeClass_; ///< per instance: index into molecule_
    std::vector<color::Oklch> molecule_;  ///< per (node, template) pair in use

    // Per-instance pair of colour classes of the last selection's two levels.
    int cachedK_ = -1, cachedK1_ = -1;
    std::vector<uint32_t> pairOf_;
    std::vector<std::pair<uint32_t, uint32_t>> pairs_;
};

} // namespace semshade
