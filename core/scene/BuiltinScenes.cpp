// Scene specs (SceneSource.hpp): "NAME?key=value" parsing, the built-in scenes, dispatch to file loaders.
#include "io/InputFile.hpp"
#include "io/Progress.hpp"
#include "scene/HivScene.hpp"
#include "scene/SceneFile.hpp"
#include "scene/SceneSource.hpp"
#include "scene/StructureImport.hpp"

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

void rejectUnknown(const SceneSpec& spec, std::initializer_list<const char*> known) {
    for (const auto& [key, value] : spec.params) {
        bool ok = false;
        for (const char* k : known) ok = ok || key == k;
        if (!ok) {
            std::string list;
            for (const char* k : known) list += std::string(list.empty() ? "" : ", ") + k;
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
        const std::string pair = rest.substr(start, amp == std::string::npos ? std::string::npos : amp - start);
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
    const PackedColor palette[3] = {packColor(90, 150, 220), packColor(235, 170, 60), packColor(120, 200, 120)};

    // Three molecule shapes: compact blobs of about 12 atoms, carbon-sized spheres.
    for (int k = 0; k < 3; ++k) {
        MoleculeTemplate t;
        t.name = "blob" + std::to_string(k);
        const int n = 10 + 2 * k;
        for (int i = 0; i < n; ++i) {
            glm::vec3 p;
            do p = glm::vec3(unit(rng), unit(rng), unit(rng));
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
        inst.position = p * spread * std::cbrt(molecules / 250.0) + (group == 2 ? glm::dvec3(40.0, 8.0, 0.0)
                                                                              : glm::dvec3(0.0));
        inst.rotation = glm::normalize(glm::dquat(gauss(rng), gauss(rng), gauss(rng), gauss(rng)));
        s.instances.push_back(inst);
    }
    s.finalize();
    return s;
}

const char* const kSceneSpecHelp =
    "Scene: builtin:hiv[?scale=F&seed=N&cut=0|1&plasma_atom_volume=V], builtin:sphere[?radius=R], "
    "builtin:spheres[?atoms=N&seed=N], a scene .json, a cellPACK recipe .json[?partial=1], or a structure file "
    "(.pdb, .ent, .cif, .mmcif, optionally .gz)[?model=N&assembly=N]";

SceneRequest resolveSceneSpec(const std::string& text) {
    const SceneSpec spec = parseSceneSpec(text);
    SceneRequest r;
    r.name = spec.name;
    if (spec.name == "builtin:sphere") {
        rejectUnknown(spec, {"radius"});
        r.kind = SceneRequest::Kind::Sphere;
        r.radius = parseNumber(spec, "radius", 10.0, 1e-3, 1e6);
        return r;
    }
    if (spec.name == "builtin:spheres") {
        rejectUnknown(spec, {"atoms", "seed"});
        r.kind = SceneRequest::Kind::Spheres;
        r.atoms = parseNumber(spec, "atoms", 3000, 1, 50'000'000);
        r.seed = parseNumber<uint32_t>(spec, "seed", 1u, 0u, 0xffffffffu);
        return r;
    }
    if (spec.name == "builtin:hiv") {
        rejectUnknown(spec, {"scale", "seed", "cut", "plasma_atom_volume"});
        r.kind = SceneRequest::Kind::Hiv;
        r.hiv.scale = parseNumber(spec, "scale", 1.0, 0.2, 2.0);
        r.hiv.seed = parseNumber<uint32_t>(spec, "seed", 1u, 0u, 0xffffffffu);
        r.hiv.cutaway = parseNumber(spec, "cut", 1, 0, 1) == 1;
        r.hiv.plasmaAtomVolume =
            parseNumber(spec, "plasma_atom_volume", r.hiv.plasmaAtomVolume, 10.0, 5000.0);
        return r;
    }
    const std::string quoted = io::quoteForMessage(spec.name);
    if (spec.name.rfind("builtin:", 0) == 0)
        throw std::invalid_argument("unknown built-in scene '" + quoted +
                                    "' (available: builtin:sphere, builtin:spheres, builtin:hiv)");
    if (isSceneFilePath(spec.name)) { // recipe.json?partial=1
        rejectUnknown(spec, {"partial"});
        r.kind = SceneRequest::Kind::SceneFile;
        r.partial = parseNumber(spec, "partial", 0, 0, 1) == 1;
        return r;
    }
    if (isStructureFilePath(spec.name)) { // file.cif?model=1&assembly=1
        rejectUnknown(spec, {"model", "assembly"});
        r.kind = SceneRequest::Kind::Structure;
        r.structure.model = parseNumber(spec, "model", 1, 1, 1'000'000);
        r.structure.assembly = parseNumber(spec, "assembly", 0, 0, 1'000'000);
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

Scene loadScene(const std::string& text, ProgressSink* progress) {
    SceneRequest r = resolveSceneSpec(text);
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
        return importStructure(r.name, r.structure);
    }
    throw std::logic_error("loadScene: unknown scene kind");
}

} // namespace semshade
