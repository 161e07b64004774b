#include "LoaderFuzz.hpp"

#include "preset/Preset.hpp"
#include "scene/CellpackRecipe.hpp"
#include "scene/SceneFile.hpp"
#include "scene/StructureImport.hpp"

#include <nlohmann/json.hpp>
#include <stdexcept>

namespace semshade::fuzz {

const std::vector<std::pair<Target, std::string>>& targets() {
    static const std::vector<std::pair<Target, std::string>> list = {{Target::Preset, "preset"},
                                                                     {Target::Scene, "scene"},
                                                                     {Target::Recipe, "recipe"},
                                                                     {Target::Pdb, "pdb"},
                                                                     {Target::Mmcif, "mmcif"}};
    return list;
}

std::string labelOf(Target target) {
    switch (target) {
    case Target::Preset:
        return "fuzz-preset.json";
    case Target::Scene:
        return "fuzz-scene.json";
    case Target::Recipe:
        return "fuzz-recipe.json";
    case Target::Pdb:
        return "fuzz.pdb";
    case Target::Mmcif:
        return "fuzz.cif";
    }
    return "fuzz";
}

std::optional<std::string> load(Target target, const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    const std::string label = labelOf(target);
    try {
        switch (target) {
        case Target::Preset:
            parsePreset(text, label);
            break;
        case Target::Scene:
            parseSceneJson(text, label);
            break;
        case Target::Recipe: {
            // The recipe reader behind parseSceneJson, with a smaller molecule budget.
            nlohmann::json root;
            try {
                root = nlohmann::json::parse(text);
            } catch (const nlohmann::json::exception&) {
                parseSceneJson(text, label); // throws its syntax error, as users see it
                throw std::logic_error("fuzz: nlohmann rejected text that parseSceneJson accepted");
            }
            RecipeOptions options;
            options.maxMolecules = kFuzzRecipeMolecules;
            options.atomVolume = kFuzzRecipeAtomVolume;
            packCellpackRecipe(root, label, options);
            break;
        }
        case Target::Pdb:
            importStructureText(text, label, false);
            break;
        case Target::Mmcif:
            importStructureText(text, label, true);
            break;
        }
    } catch (const std::invalid_argument& e) {
        return std::string(e.what());
    }
    return std::nullopt;
}

} // namespace semshade::fuzz
