// Procedural stand-ins for molecules whose atomic structure is not at hand: compact shapes
// of realistic size and atom density, sized from molecular mass, seeded and deterministic.
//
// Sizing: volume V = M · 1.66054 / ρ Å^3 (M in Da, ρ in g/cm^3; proteins ρ ≈ 1.35, so
// V ≈ 1.23 Å^3 per Da). Atoms: one sphere per `atomVolume` Å^3 of that volume (20 Å^3 is
// the heavy-atom density of a folded protein), filled on a jittered lattice inside a
// bumpy implicit shape (a union of ellipsoidal lobes), so the count is exact:
// round(V / atomVolume). Heavy-atom radii are Bondi's (C 1.70, N 1.55, O 1.52, S 1.80 Å);
// coarser spheres (atomVolume > 20) scale their radii by cbrt(atomVolume / 20).
#pragma once

#include "scene/Scene.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace semshade {

constexpr double kProteinDensity = 1.35;  ///< g/cm^3
constexpr double kHeavyAtomVolume = 20.0; ///< Å^3 of folded protein per heavy atom
constexpr double kDaltonGrams = 1.66053907e-24;

/// Molecular volume in Å^3 of a molecule of `massDa` at `density` g/cm^3.
double volumeFromMass(double massDa, double density = kProteinDensity);
/// Radius in Å of the sphere of that volume.
double radiusFromMass(double massDa, double density = kProteinDensity);

enum class MoleculeShape {
    Globular,   ///< one to three ellipsoidal lobes (`subunits`), bumpy surface
    Sphere,     ///< a smooth ball (lipoprotein particles)
    Chain,      ///< `subunits` beads on a smooth curve of `length` Å (heparin, factor H)
    Trinodular, ///< fibrinogen-like: a central and two end nodules joined by rods, `length` Å
    YShaped,    ///< antibodies: `subunits` Y units (Fc + two Fab) around a centre (1 IgG, 2 IgA, 5 IgM)
};

/// Parses "globular", "sphere", "chain", "trinodular", "y"; throws std::invalid_argument.
MoleculeShape parseMoleculeShape(const std::string& text);
const char* toString(MoleculeShape shape);

struct ProceduralSpec {
    double massDa = 50000.0;
    uint32_t seed = 1;
    MoleculeShape shape = MoleculeShape::Globular;
    int subunits = 0;                     ///< 0: the shape's default
    double length = 0.0;                  ///< Å, Chain/Trinodular; 0: from mass
    double density = kProteinDensity;     ///< g/cm^3
    double atomVolume = kHeavyAtomVolume; ///< Å^3 per sphere
    double roughness = 2.5;               ///< Å amplitude of the surface bumps
    PackedColor color = packColor(200, 200, 200);
};

/// Limits enforced by makeProceduralMolecule (and thereby by scene files).
constexpr double kMaxProceduralMassDa = 1e8;
constexpr uint64_t kMaxProceduralAtoms = 5'000'000;

/// Throws std::invalid_argument naming the first bad field (non-finite, out of range, too many atoms).
void validate(const ProceduralSpec& spec);
/// Number of spheres makeProceduralMolecule will produce.
uint64_t proceduralAtomCount(const ProceduralSpec& spec);

/// An ellipsoidal lobe of a procedural shape, in template coordinates (Å).
struct Lobe {
    glm::dvec3 centre{0.0};
    glm::dvec3 semiAxes{10.0};
    glm::dquat rotation{1, 0, 0, 0};
};

/// The molecule, centred on its lobes' centroid. Same spec → identical atoms.
MoleculeTemplate makeProceduralMolecule(const std::string& name, const ProceduralSpec& spec);

/// Fills the union of `lobes` (scaled together until exactly round(V / atomVolume) lattice
/// points are inside) with atoms; the molecule keeps the lobes' coordinates (no recentring).
/// Colour and radii as makeProceduralMolecule.
MoleculeTemplate makeLobedMolecule(const std::string& name, const std::vector<Lobe>& lobes,
                                   const ProceduralSpec& spec);

/// A lipid as two spheres along +z: tail at z = 8 Å, head at z = 16.3 Å, both 3.7 Å radius
/// (lipids 65 Å^2 apart on a Fibonacci sphere come no closer than ~7.6 Å).
/// Placed at a bilayer's mid-plane with +z along a leaflet's outward direction, two leaflets
/// make a 40 Å thick membrane.
MoleculeTemplate makeLipid(const std::string& name, PackedColor head, PackedColor tail);

/// An oligomer: copies of `unit` at the given placements, colours kept.
MoleculeTemplate assemble(const std::string& name, const MoleculeTemplate& unit,
                          const std::vector<std::pair<glm::dvec3, glm::dquat>>& placements);

/// Scales sRGB brightness of a packed colour (alpha kept), clamped.
PackedColor shadeColor(PackedColor c, double factor);

} // namespace semshade
