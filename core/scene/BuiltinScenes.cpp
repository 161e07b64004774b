// Scene specs (SceneSource.hpp): "NAME?key=value" parsing, the built-in scenes, dispatch to file loaders.
#include "io/InputFile.hpp"
#include "io/Progress.hpp"
#include "scene/HivScene.hpp"
#include "scene/SceneFile.hpp"
#include "scene/SceneSource.hpp"
#include "scene/StructureImport.hpp"
#include "shared/schema.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <random>
#include <sstream>
#include <stdexcept>

namespace semshade {
namespace {

/// A limit as a user writes it ("0.001", "1000000"), not std::to_string's "0.001000".
template <typename T> std::string limitText(T v) {
    std::ostringstream o;
    o << v;
    return o.str();
}

using Kind = SceneRequest::Kind;

struct SceneParam {
    Kind kind;
    std::string_view key, valueName; ///< the value's name in help: "F" in scale=F
    double min, max;
    std::string_view help;
};
#define SEMSHADE_X_SCENE_PARAM(kind, key, valueName, min, max, help)                                         \
    {Kind::kind, key, valueName, min, max, help},
constexpr SceneParam kSceneParams[] = {SEMSHADE_SCENE_PARAMS(SEMSHADE_X_SCENE_PARAM)};
#undef SEMSHADE_X_SCENE_PARAM

const SceneParam& sceneParam(Kind kind, std::string_view key) {
    for (const SceneParam& p : kSceneParams)
        if (p.kind == kind && p.key == key) return p;
    throw std::logic_error("no scene parameter " + std::string(key) + " for this kind of scene");
}

template <typename T> T parseNumber(const SceneSpec& spec, const std::string& key, T fallback, T lo, T hi) {
    const auto it = spec.params.find(key);
    if (it == spec.params.end()) return fallback;
    T value{};
    const std::string& s = it->second;
    const std::string named = "scene " + io::quoteForMessage(spec.name, 200) + ": parameter " +
                              io::quoteForMessage(key, 40) + "='" + io::quoteForMessage(s) + "'";
    const std::string range = "[" + limitText(lo) + ", " + limitText(hi) + "]";
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (ec == std::errc::result_out_of_range && ptr == s.data() + s.size())
        throw std::invalid_argument(named + " is outside " + range);
    if (ec != std::errc() || ptr != s.data() + s.size())
        throw std::invalid_argument(named + " is not a number");
    // Written so that NaN (from_chars reads "nan") fails it too.
    if (!(value >= lo && value <= hi)) throw std::invalid_argument(named + " is outside " + range);
    return value;
}

// The parameter `key` of a `kind` scene, in its range from the schema (`fallback` if absent).
template <typename T> T parseParam(const SceneSpec& spec, Kind kind, const std::string& key, T fallback) {
    const SceneParam& p = sceneParam(kind, key);
    return parseNumber<T>(spec, key, fallback, T(p.min), T(p.max));
}

void rejectUnknown(const SceneSpec& spec, Kind kind) {
    for (const auto& [key, value] : spec.params) {
        bool ok = false;
        for (const SceneParam& p : kSceneParams)
            ok = ok || (p.kind == kind && key == p.key);
        if (!ok) {
            std::string list;
            for (const SceneParam& p : kSceneParams)
                if (p.kind == kind) list += (list.empty() ? "" : ", ") + std::string(p.key);
            throw std::invalid_argument("scene " + io::quoteForMessage(spec.name) + ": unknown parameter '" +
                                        io::quoteForMessage(key, 40) +
                                        "' (known: " + (list.empty() ? "none" : list) + ")");
        }
    }
}

} // namespace

SceneSpec parseSceneSpec(const std::string& text) {
    SceneSpec spec;
    const auto q = text.find('?');
    spec.name = text.substr(0, q);
    if (spec.name.empty())
        throw std::invalid_argument("scene '" + io::quoteForMessage(text) +
                                    "': empty scene name (use builtin:sphere, builtin:spheres "
                                    "or a file path)");
    if (q == std::string::npos) return spec;
    std::string rest = text.substr(q + 1);
    size_t start = 0;
    while (start <= rest.size()) {
        const auto amp = rest.find('&', start);
        const std::string pair =
            rest.substr(start, amp == std::string::npos ? std::string::npos : amp - start);
        const auto eq = pair.find('=');
        if (pair.empty() || eq == std::string::npos || eq == 0)
            throw std::invalid_argument("scene " + io::quoteForMessage(text) + ": expected key=value, got '" +
                                        io::quoteForMessage(pair, 40) + "'");
        spec.params[pair.substr(0, eq)] = pair.substr(eq + 1);
        if (amp == std::string::npos) break;
        start = amp + 1;
    }
    return spec;
}

Scene makeSphereScene(glm::dvec3 centre, double radius) {
    Scene s;
    s.name = "builtin:sphere";
    const int node = s.addNode("sphere", -1, packColor(230, 120, 60));
    MoleculeTemplate t;
    t.name = "sphere";
    t.atoms.push_back(glm::vec4(0.0f, 0.0f, 0.0f, static_cast<float>(radius)));
    t.colors.push_back(packColor(230, 120, 60));
    t.elements.push_back("C");
    s.templates.push_back(t);
    Instance inst;
    inst.node = static_cast<uint32_t>(node);
    inst.position = centre;
    s.instances.push_back(inst);
    s.finalize();
    return s;
}

Scene makeSpheresScene(int atoms, uint32_t seed) {
    Scene s;
    s.name = "builtin:spheres";
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    std::normal_distribution<double> gauss(0.0, 1.0);

    const int cluster = s.addNode("cluster", -1, packColor(90, 150, 220));
    const int core = s.addNode("core", cluster, packColor(235, 170, 60));
    const int satellite = s.addNode("satellite", -1, packColor(120, 200, 120));
    const PackedColor palette[3] = {packColor(90, 150, 220), packColor(235, 170, 60),
                                    packColor(120, 200, 120)};

    // Three molecule shapes: compact blobs of about 12 atoms, carbon-sized spheres.
    for (int k = 0; k < 3; ++k) {
        MoleculeTemplate t;
        t.name = "blob" + std::to_string(k);
        const int n = 10 + 2 * k;
        for (int i = 0; i < n; ++i) {
            glm::vec3 p;
            do
                p = glm::vec3(unit(rng), unit(rng), unit(rng));
            while (glm::dot(p, p) > 1.0f);
            t.atoms.push_back(glm::vec4(p * 3.5f, 1.5f + 0.3f * unit(rng)));
            t.colors.push_back(palette[k]);
            t.elements.push_back("C");
        }
        s.templates.push_back(t);
    }
    const int molecules = std::max(1, atoms / 12);
    for (int i = 0; i < molecules; ++i) {
        Instance inst;
        const int group = i % 5 == 0 ? 2 : (i % 3 == 0 ? 1 : 0);
        const uint32_t nodes[3] = {uint32_t(cluster), uint32_t(core), uint32_t(satellite)};
        inst.node = nodes[group];
        inst.templateIndex = static_cast<uint32_t>(group);
        const double spread = group == 1 ? 6.0 : 13.0;
        glm::dvec3 p(gauss(rng), gauss(rng), gauss(rng));
        inst.position = p * spread * std::cbrt(molecules / 250.0) +
                        (group == 2 ? glm::dvec3(40.0, 8.0, 0.0) : glm::dvec3(0.0));
        inst.rotation = glm::normalize(glm::dquat(gauss(rng), gauss(rng), gauss(rng), gauss(rng)));
        s.instances.push_back(inst);
    }
    s.finalize();
    return s;
}

namespace {
// "[?key=V&key=V]" of a kind's parameters.
std::string paramSyntax(Kind kind) {
    std::string out;
    for (const SceneParam& p : kSceneParams)
        if (p.kind == kind)
            out += (out.empty() ? "[?" : "&") + std::string(p.key) + "=" + std::string(p.valueName);
    return out.empty() ? out : out + "]";
}
std::string sceneSpecHelp() {
    return "Scene: builtin:hiv" + paramSyntax(Kind::Hiv) + ", builtin:sphere" + paramSyntax(Kind::Sphere) +
           ", builtin:spheres" + paramSyntax(Kind::Spheres) + ", a scene .json, a cellPACK recipe .json" +
           paramSyntax(Kind::SceneFile) + ", or a structure file (.pdb, .ent, .cif, .mmcif, optionally .gz)" +
           paramSyntax(Kind::Structure);
}
} // namespace

const std::string kSceneSpecHelp = sceneSpecHelp();

std::string_view sceneParamHelp(SceneRequest::Kind kind, std::string_view key) {
    return sceneParam(kind, key).help;
}

SceneRequest resolveSceneSpec(const std::string& text) {
    const SceneSpec spec = parseSceneSpec(text);
    SceneRequest r;
    r.name = spec.name;
    if (spec.name == "builtin:sphere") {
        r.kind = Kind::Sphere;
        rejectUnknown(spec, r.kind);
        r.radius = parseParam(spec, r.kind, "radius", r.radius);
        return r;
    }
    if (spec.name == "builtin:spheres") {
        r.kind = Kind::Spheres;
        rejectUnknown(spec, r.kind);
        r.atoms = parseParam(spec, r.kind, "atoms", r.atoms);
        r.seed = parseParam(spec, r.kind, "seed", r.seed);
        return r;
    }
    if (spec.name == "builtin:hiv") {
        r.kind = Kind::Hiv;
        rejectUnknown(spec, r.kind);
        r.hiv.scale = parseParam(spec, r.kind, "scale", 1.0);
        r.hiv.seed = parseParam(spec, r.kind, "seed", 1u);
        r.hiv.cutaway = parseParam(spec, r.kind, "cut", 1) == 1;
        r.hiv.plasmaAtomVolume = parseParam(spec, r.kind, "plasma_atom_volume", r.hiv.plasmaAtomVolume);
        return r;
    }
    const std::string quoted = io::quoteForMessage(spec.name);
    if (spec.name.rfind("builtin:", 0) == 0)
        throw std::invalid_argument("unknown built-in scene '" + quoted +
                                    "' (available: builtin:sphere, builtin:spheres, builtin:hiv)");
    if (isSceneFilePath(spec.name)) { // recipe.json?partial=1
        r.kind = Kind::SceneFile;
        rejectUnknown(spec, r.kind);
        r.partial = parseParam(spec, r.kind, "partial", 0) == 1;
        return r;
    }
    if (isStructureFilePath(spec.name)) { // file.cif?model=1&assembly=1
        r.kind = Kind::Structure;
        rejectUnknown(spec, r.kind);
        r.structure.model = parseParam(spec, r.kind, "model", 1);
        r.structure.assembly = parseParam(spec, r.kind, "assembly", 0);
        return r;
    }
    std::error_code ec;
    if (!std::filesystem::exists(spec.name, ec))
        throw std::invalid_argument(
            "scene file " + quoted +
            ": no such file (built-in scenes: builtin:sphere, builtin:spheres, builtin:hiv)");
    throw std::invalid_argument(
        "scene file " + quoted +
        ": unknown file type (scene files: .json; structure files: .pdb, .ent, .cif, .mmcif, "
        "optionally .gz)");
}

Scene loadScene(const std::string& text, ProgressSink* progress,
                const std::vector<StructureSelection>& selections) {
    SceneRequest r = resolveSceneSpec(text);
    if (!selections.empty() && r.kind != SceneRequest::Kind::Structure)
        throw std::invalid_argument(selections[0].where + " selection '" + selections[0].text +
                                    "': selections apply to structure files (.pdb, .cif), not " + r.name);
    switch (r.kind) {
    case SceneRequest::Kind::Sphere:
        return makeSphereScene(glm::dvec3(0.0), r.radius);
    case SceneRequest::Kind::Spheres: {
        ProgressStep step = startStep(progress, "building builtin:spheres"); // 50 million atoms take seconds
        Scene s = makeSpheresScene(r.atoms, r.seed);
        step.done(formatCount(s.atomCount()) + " atoms");
        return s;
    }
    case SceneRequest::Kind::Hiv:
        return makeHivScene(r.hiv, nullptr, progress);
    case SceneRequest::Kind::SceneFile:
        return readSceneFile(r.name, progress, r.partial);
    case SceneRequest::Kind::Structure:
        r.structure.progress = progress;
        r.structure.selections = selections;
        return importStructure(r.name, r.structure);
    }
    throw std::logic_error("loadScene: unknown scene kind");
}

} // namespace semshade
