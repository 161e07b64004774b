// Stand-in specs read from recipe objects, and the built-in plasma recipe (RecipeStandIns.hpp).
#include "scene/RecipeStandIns.hpp"

#include <cmath>
#include <map>
#include <stdexcept>

namespace semshade {
namespace {

using json = nlohmann::json;

[[noreturn]] void fail(const std::string& pointer, const std::string& what) {
    throw std::invalid_argument(pointer + ": " + what);
}

double finiteNumber(const json& j, const std::string& pointer) {
    if (!j.is_number()) fail(pointer, "expected a number");
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(pointer, "must be finite");
    return v;
}

// Recipe colours are [r, g, b] in 0–1, rounded to the nearest byte.
PackedColor recipeColor(const json& c, const std::string& pointer) {
    if (!c.is_array() || c.size() != 3) fail(pointer, "expected [r, g, b] in 0–1");
    uint8_t v[3];
    for (size_t i = 0; i < 3; ++i) {
        const double x = finiteNumber(c[i], pointer + "/" + std::to_string(i));
        if (x < 0.0 || x > 1.0)
            fail(pointer + "/" + std::to_string(i), "colour components must lie in [0, 1]");
        v[i] = uint8_t(std::lround(x * 255.0));
    }
    return packColor(v[0], v[1], v[2]);
}

std::map<std::string, ProceduralSpec> readKnownStandIns() {
    std::map<std::string, ProceduralSpec> known;
    const json& objects = builtinPlasmaRecipe().at("objects");
    for (auto it = objects.begin(); it != objects.end(); ++it) {
        const std::string pointer = "builtin plasma recipe: /objects/" + it.key();
        ProceduralSpec spec = readStandIn(it->at("stand_in"), pointer + "/stand_in");
        spec.color = recipeColor(it->at("color"), pointer + "/color");
        known.emplace(it.key(), spec);
    }
    return known;
}

} // namespace

ProceduralSpec readStandIn(const json& standIn, const std::string& pointer) {
    if (!standIn.is_object()) fail(pointer, "expected {\"mass_da\": Da, \"shape\": name, ...}");
    for (auto it = standIn.begin(); it != standIn.end(); ++it)
        if (it.key() != "mass_da" && it.key() != "shape" && it.key() != "subunits" && it.key() != "length" &&
            it.key() != "density")
            fail(pointer + "/" + it.key(), "unknown field (mass_da, shape, subunits, length, density)");
    ProceduralSpec spec;
    if (!standIn.contains("mass_da")) fail(pointer, "a stand-in needs 'mass_da'");
    spec.massDa = finiteNumber(standIn["mass_da"], pointer + "/mass_da");
    if (standIn.contains("shape")) {
        if (!standIn["shape"].is_string()) fail(pointer + "/shape", "expected a shape name");
        try {
            spec.shape = parseMoleculeShape(standIn["shape"].get<std::string>());
        } catch (const std::invalid_argument& e) {
            fail(pointer + "/shape", e.what());
        }
    }
    if (standIn.contains("subunits")) {
        const json& s = standIn["subunits"];
        if (!s.is_number_integer() || s.get<long long>() < 0 || s.get<long long>() > 1000)
            fail(pointer + "/subunits", "expected an integer in [0, 1000]");
        spec.subunits = s.get<int>();
    }
    if (standIn.contains("length")) spec.length = finiteNumber(standIn["length"], pointer + "/length");
    if (standIn.contains("density")) spec.density = finiteNumber(standIn["density"], pointer + "/density");
    return spec;
}

const json& builtinPlasmaRecipe() {
    static const json recipe = json::parse(builtinPlasmaRecipeText());
    return recipe;
}

const ProceduralSpec* knownStandIn(const std::string& name) {
    static const std::map<std::string, ProceduralSpec> known = readKnownStandIns();
    const auto it = known.find(name);
    return it == known.end() ? nullptr : &it->second;
}

} // namespace semshade
