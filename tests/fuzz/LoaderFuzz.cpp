#include "LoaderFuzz.hpp"

#include "preset/Preset.hpp"
#include "scene/CellpackRecipe.hpp"
#include "scene/SceneFile.hpp"
#include "scene/SceneSource.hpp"
#include "scene/StructureImport.hpp"

#include <nlohmann/json.hpp>
#include <stdexcept>

namespace semshade::fuzz {

const std::vector<std::pair<Target, std::string>>& targets() {
    static const std::vector<std::pair<Target, std::string>> list = {
        {Target::Preset, "preset"},       {Target::Scene, "scene"},
        {Target::Recipe, "recipe"},       {Target::Pdb, "pdb"},
        {Target::Mmcif, "mmcif"},         {Target::Image, "image"},
        {Target::SceneSpec, "scenespec"}, {Target::Cli, "cli"}};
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
    case Target::Image:
        return "fuzz-image";
    case Target::SceneSpec:
        return "scene";
    case Target::Cli:
        return "semshade: error: ";
    }
    return "fuzz";
}

std::string messageProblem(Target target, const std::string& m) {
    if (m.empty()) return "empty message";
    if (m.size() > 400) return "longer than 400 bytes";
    for (const char c : m)
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return "a control character or line break";
    if (m.find(labelOf(target)) == std::string::npos)
        return "does not name the input '" + labelOf(target) + "'";
    return "";
}

std::optional<std::string> load(Target target, const uint8_t* data, size_t size) {
    if (target == Target::Image) return loadImage(data, size);
    if (target == Target::Cli) return parseArguments(data, size);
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
        case Target::SceneSpec:
            resolveSceneSpec(text);
            break;
        case Target::Image:
        case Target::Cli:
            break;
        }
    } catch (const std::invalid_argument& e) {
        return std::string(e.what());
    }
    return std::nullopt;
}

} // namespace semshade::fuzz
