// builtin:hiv — an HIV-1 virion in blood plasma, packed procedurally (the paper's scene, Fig. 1).
//
// Hierarchy (node paths):
//   plasma                 the cellPACK blood-plasma recipe (18 ingredients, recipe counts per
//                          volume) in a 300 Å thick slab around the virion's equator: the
//                          built-in recipe core/scene/recipes/blood-plasma.json, read by the
//                          recipe loader (CellpackRecipe.hpp, RecipeStandIns.hpp)
//   virion                 lumen proteins between matrix and capsid (CypA, Vpr, protease)
//   virion/envelope        lipid bilayer (two leaflets of two-sphere lipids), Env trimer spikes,
//                          matrix (MA) trimer layer beneath the inner leaflet
//   virion/capsid          fullerene-like cone of CA hexamers with 7 + 5 pentamers at the ends
//   virion/capsid/genome   two RNA strands as bead chains, nucleocapsid (NC), RT and IN
//
// Dimensions at scale 1 (Å): membrane mid-plane radius 560 (outer diameter 1160, 40 thick);
// capsid a round cone 1000 long, 500 and 200 wide at its ends, its axis along +y (wide end
// down); plasma slab 2400 × 2400 × 300 around the virion's equator. The virion centre is
// the origin. With `cutaway` (default) the front half (z > 0) of the virion is left out, all
// but the genome, so the default camera (on +z, looking down −z) sees into it: capsid,
// genome, the membrane's section and the matrix lining the back half. The scene's centre is
// then the virion centre in x and y and about 160 Å behind it in z (the bounds lose the front
// half); with cutaway off it is the virion centre.
//
// Molecules are procedural stand-ins sized from mass (ProceduralMolecule.hpp). Virion proteins
// use heavy-atom density (20 Å^3 per atom). At the recipe's concentration a plasma slab of
// this size holds ~12 million heavy atoms, so plasma stand-ins default to coarser spheres
// (`plasmaAtomVolume`, Å^3 per sphere) to keep the default scene near 2.5 million atoms; set
// it to 20 for heavy-atom plasma. `scale` multiplies every compartment dimension (molecule
// sizes stay real); copy numbers follow the areas and volumes.
#pragma once

#include "scene/ProceduralMolecule.hpp"
#include "scene/Scene.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace semshade {

class ProgressSink;

struct HivParams {
    double scale = 1.0; ///< [0.2, 2]
    uint32_t seed = 1;
    bool cutaway = true;
    double plasmaAtomVolume = 300.0; ///< Å^3 per sphere for plasma stand-ins; 20 = heavy atoms
};

/// The geometry actually built (Å), for tests and `semshade info`.
struct HivLayout {
    double membraneMidRadius = 0, membraneThickness = 40;
    double capsidLength = 0, capsidWideDiameter = 0, capsidNarrowDiameter = 0;
    glm::dvec3 capsidAxis{0, 1, 0}; ///< unit, from the wide towards the narrow end
    glm::dvec3 capsidWideCentre{0.0}, capsidNarrowCentre{0.0};
    double capsidWideRadius = 0, capsidNarrowRadius = 0; ///< outer surface
    double plasmaWidth = 0, plasmaThickness = 0;
    double plasmaVolume = 0; ///< Å^3, slab minus the virion
};

/// Requested and placed copies of one kind of molecule.
struct HivCount {
    std::string templateName;
    std::string node;
    int requested = 0;
    int placed = 0; ///< before the cut-away
    int kept = 0;   ///< after it
};

struct HivReport {
    HivLayout layout;
    std::vector<HivCount> counts;
};

/// Throws std::invalid_argument naming a parameter outside its range. Reports "building
/// builtin:hiv" and, inside it, the packing of each part to `progress` (optional).
Scene makeHivScene(const HivParams& params = {}, HivReport* report = nullptr,
                   ProgressSink* progress = nullptr);

} // namespace semshade
