// cellPACK recipes (format 2.x, mesoscope/cellpack docs/RECIPE_SCHEMA_2.0.md), packed with the
// same packer as builtin:hiv. A `.json` scene path whose top level has "format_version" or
// "composition" is read as a recipe.
//
// What is read: `name`, `bounding_box` (Å), `objects` (`color` [r, g, b] in 0–1, `radius` Å,
// `inherit`), and `composition`: the root entry (the one no other entry lists) becomes the top
// compartment, named by its id; its `regions.interior` items {object, count} are packed at
// random into the bounding box (centres inside it, largest first, as builtin:hiv's plasma).
// Molecules are procedural stand-ins (the recipes' atomic structures are not local): sized from
// the object's `radius` when it has one, else from the mass and shape semshade knows for the
// ingredient (the blood-plasma ingredients of HivScene.hpp), else the recipe is refused with the
// object's JSON path. Not yet supported (refused with a message naming the entry): compartments
// with their own geometry (composition entries with an `object` that hold regions), `surface`
// and leaflet regions. Limits: 1,000,000 molecules per recipe, counts integers ≥ 0.
#pragma once

#include "scene/Scene.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace semshade {

constexpr long long kMaxRecipeMolecules = 1'000'000;

struct RecipeCount {
    std::string object;
    int requested = 0, placed = 0;
};

struct RecipeOptions {
    uint32_t seed = 1;
    double atomVolume = 20.0; ///< Å^3 per sphere of the stand-ins (20 = heavy atoms)
};

/// True when a parsed JSON document looks like a cellPACK recipe rather than a scene file.
bool isCellpackRecipe(const nlohmann::json& root);

/// Builds and packs the recipe. Errors: std::invalid_argument("label: /json/path: what").
Scene packCellpackRecipe(const nlohmann::json& root, const std::string& label, const RecipeOptions& options = {},
                         std::vector<RecipeCount>* counts = nullptr);

} // namespace semshade
