// cellPACK recipes (format 2.x, mesoscope/cellpack docs/RECIPE_SCHEMA_2.0.md), packed with the
// same packer as builtin:hiv. A `.json` scene path whose top level has "format_version" or
// "composition" is read as a recipe.
//
// What is read: `name`, `bounding_box` (Å), `objects` (`color` [r, g, b] in 0–1, `radius` Å,
// `inherit`), and `composition`:
//   - the root entry (the one no other entry lists) is the bounding box and the top compartment,
//     named by its id;
//   - a region item is {object, count} (an ingredient), or a string naming another composition
//     entry: an ingredient entry {object, count}, or a compartment (an entry with `regions`);
//   - compartments are spheres: their `object` needs a `radius` (mesh geometry is refused), their
//     `count` (default 1) copies are placed at random (seeded) wholly inside the parent, clear of
//     their sibling compartments, each a child node of the parent's node (named by the entry id,
//     "id 1", "id 2", ... for several copies), and their own regions are read the same way,
//     nested up to kMaxRecipeDepth;
//   - `interior` ingredients are packed inside their compartment, outside the compartments
//     within it: wholly inside for a sphere, centres inside for a bounding box that holds no
//     compartments (as cellPACK counts them, and as builtin:hiv's plasma);
//   - `surface` ingredients (compartments only) go to a child node "surface" of the
//     compartment: centres within kRecipeSurfaceTolerance of the sphere, the molecule's +z
//     along the outward normal;
//   - counts are per compartment copy; every molecule of every compartment is packed in one
//     pass of the packer (largest first, no overlaps beyond its 2 Å tolerance).
// Molecules are procedural stand-ins (the recipes' atomic structures are not local): sized from
// the object's `radius` when it has one, else from its `stand_in` (RecipeStandIns.hpp), else from
// the stand-in of the object of that name in the built-in blood-plasma recipe, else the recipe is
// refused with the object's JSON path. Other regions (leaflets, gradients) are refused naming the entry.
// Limits: 1,000,000 molecules per recipe, 1,000 compartments, counts integers ≥ 0. A recipe
// whose molecules do not all fit is refused, naming the ingredient (or, with ?partial=1, packed
// as far as it goes with a warning); an ingredient stops after kRecipeGiveUpCopies copies in a
// row found no room, so an overfull recipe fails in seconds rather than minutes.
#pragma once

#include "scene/ProceduralMolecule.hpp"
#include "scene/Scene.hpp"

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace semshade {

class ProgressSink;

constexpr long long kMaxRecipeMolecules = 1'000'000;
constexpr long long kMaxRecipeCompartments = 1'000;
constexpr int kMaxRecipeDepth = 32;
constexpr double kRecipeSurfaceTolerance = 1.0; ///< Å: surface ingredients' centres off the sphere

struct RecipeCount {
    std::string object;
    int requested = 0, placed = 0;
    std::string compartment; ///< node path the molecules went to ("space", "space/cell/surface")
};

/// Where a compartment went (the root's bounding box has radius < 0).
struct RecipeCompartment {
    std::string path;
    glm::dvec3 centre{0.0};
    double radius = -1.0;
};

struct RecipeOptions {
    uint32_t seed = 1;
    double atomVolume = 20.0;                     ///< Å^3 per sphere of the stand-ins (20 = heavy atoms)
    long long maxMolecules = kMaxRecipeMolecules; ///< refuse recipes asking for more (fuzzing lowers it)
    ProgressSink* progress = nullptr;             ///< reports "packing recipe NAME" (optional)
    /// A recipe that does not fit its space is an error naming the first ingredient short
    /// (its count's JSON path, placed of asked); with this, a warning in Scene::warnings and
    /// the molecules that fit. Scene spec: recipe.json?partial=1.
    bool allowPartial = false;
    /// The stand-ins' seeds count up from this, one per object in order of first use.
    uint32_t firstStandInSeed = 1;
};

/// One ingredient entry of a recipe: its object, count and stand-in (seed, atom volume and
/// roughness set as packCellpackRecipe sets them).
struct RecipeIngredient {
    std::string object;
    int count = 0;
    ProceduralSpec standIn;
};

/// A recipe without compartments, read but not packed: for callers that place the ingredients
/// into a space of their own (builtin:hiv's plasma slab).
struct RecipeContents {
    std::string name;
    glm::dvec3 boundsMin{0.0}, boundsMax{0.0}; ///< the bounding box the counts refer to
    std::vector<RecipeIngredient> ingredients; ///< in recipe order
    double boundsVolume() const {
        const glm::dvec3 e = boundsMax - boundsMin;
        return e.x * e.y * e.z;
    }
};

/// Consecutive copies of one ingredient that find no room (each after 200 tries) before the
/// packer stops trying it: the space is full for that molecule.
constexpr int kRecipeGiveUpCopies = 16;

/// True when a parsed JSON document looks like a cellPACK recipe rather than a scene file.
bool isCellpackRecipe(const nlohmann::json& root);

/// Reads and validates a recipe as packCellpackRecipe does, without packing it; a recipe with
/// compartments is refused. Errors: std::invalid_argument("label: /json/path: what").
RecipeContents readFlatRecipe(const nlohmann::json& root, const std::string& label,
                              const RecipeOptions& options = {});

/// Builds and packs the recipe. Errors: std::invalid_argument("label: /json/path: what").
Scene packCellpackRecipe(const nlohmann::json& root, const std::string& label,
                         const RecipeOptions& options = {}, std::vector<RecipeCount>* counts = nullptr,
                         std::vector<RecipeCompartment>* compartments = nullptr);

} // namespace semshade
