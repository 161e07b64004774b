#include "scene/CellpackRecipe.hpp"

#include "scene/HivScene.hpp"
#include "scene/Packer.hpp"
#include "scene/ProceduralMolecule.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

namespace semshade {
namespace {

using json = nlohmann::json;

struct Ctx {
    std::string label;
    [[noreturn]] void fail(const std::string& ptr, const std::string& what) const {
        throw std::invalid_argument(label + ": " + (ptr.empty() ? std::string("/") : ptr) + ": " + what);
    }
    double number(const json& j, const std::string& ptr) const {
        if (!j.is_number()) fail(ptr, "expected a number");
        const double v = j.get<double>();
        if (!std::isfinite(v)) fail(ptr, "must be finite");
        return v;
    }
};

// JSON pointer escaping of a key (RFC 6901).
std::string key(const std::string& k) {
    std::string out;
    for (const char c : k) {
        if (c == '~') out += "~0";
        else if (c == '/') out += "~1";
        else out += c;
    }
    return out;
}

// An object with its `inherit` chain merged (own fields win).
json resolveObject(const Ctx& ctx, const json& objects, const std::string& name, std::set<std::string>& seen) {
    const std::string ptr = "/objects/" + key(name);
    const auto it = objects.find(name);
    if (it == objects.end()) ctx.fail(ptr, "unknown object '" + name + "'");
    if (!it->is_object()) ctx.fail(ptr, "expected an object");
    if (!seen.insert(name).second) ctx.fail(ptr + "/inherit", "inherit cycle through '" + name + "'");
    json merged = json::object();
    if (it->contains("inherit") && (*it)["inherit"].is_string())
        merged = resolveObject(ctx, objects, (*it)["inherit"].get<std::string>(), seen);
    for (auto f = it->begin(); f != it->end(); ++f) merged[f.key()] = f.value();
    return merged;
}

PackedColor colorOf(const Ctx& ctx, const json& c, const std::string& ptr, PackedColor fallback) {
    if (c.is_null()) return fallback;
    if (!c.is_array() || c.size() < 3) ctx.fail(ptr, "expected [r, g, b] in 0–1");
    uint8_t v[3];
    for (int i = 0; i < 3; ++i) {
        double x = ctx.number(c[size_t(i)], ptr + "/" + std::to_string(i));
        if (x < 0.0 || x > 1.0) ctx.fail(ptr + "/" + std::to_string(i), "colour components must lie in [0, 1]");
        v[i] = uint8_t(std::lround(x * 255.0));
    }
    return packColor(v[0], v[1], v[2]);
}

} // namespace

bool isCellpackRecipe(const json& root) {
    return root.is_object() && (root.contains("format_version") || root.contains("composition"));
}

Scene packCellpackRecipe(const json& root, const std::string& label, const RecipeOptions& options,
                         std::vector<RecipeCount>* counts) {
    const Ctx ctx{label};
    if (root.contains("format_version")) {
        const json& fv = root["format_version"];
        const std::string v = fv.is_string() ? fv.get<std::string>() : fv.dump();
        if (v.empty() || v[0] != '2')
            ctx.fail("/format_version", "unsupported cellPACK format '" + v + "' (this reader knows 2.x)");
    }
    for (const char* k : {"objects", "composition"})
        if (!root.contains(k) || !root[k].is_object()) ctx.fail("", std::string("a recipe needs an object '") + k + "'");
    const json& objects = root["objects"];
    const json& composition = root["composition"];

    // Bounding box.
    if (!root.contains("bounding_box")) ctx.fail("", "missing 'bounding_box' [[min x, y, z], [max x, y, z]]");
    const json& bb = root["bounding_box"];
    if (!bb.is_array() || bb.size() != 2 || !bb[0].is_array() || !bb[1].is_array() || bb[0].size() != 3 ||
        bb[1].size() != 3)
        ctx.fail("/bounding_box", "expected [[min x, y, z], [max x, y, z]]");
    glm::dvec3 lo, hi;
    for (int i = 0; i < 3; ++i) {
        lo[i] = ctx.number(bb[0][size_t(i)], "/bounding_box/0/" + std::to_string(i));
        hi[i] = ctx.number(bb[1][size_t(i)], "/bounding_box/1/" + std::to_string(i));
        if (!(hi[i] > lo[i])) ctx.fail("/bounding_box", "max must exceed min on every axis");
        if (hi[i] - lo[i] > 1e6) ctx.fail("/bounding_box", "extents beyond 1e6 Å are refused");
    }

    // The root of the composition: the entry no other entry lists.
    std::set<std::string> referenced;
    for (auto e = composition.begin(); e != composition.end(); ++e) {
        if (!e->is_object()) ctx.fail("/composition/" + key(e.key()), "expected an object");
        if (!e->contains("regions")) continue;
        const json& regions = (*e)["regions"];
        if (!regions.is_object()) ctx.fail("/composition/" + key(e.key()) + "/regions", "expected an object");
        for (auto r = regions.begin(); r != regions.end(); ++r)
            if (r->is_array())
                for (const auto& item : *r)
                    if (item.is_string()) referenced.insert(item.get<std::string>());
    }
    std::vector<std::string> roots;
    for (auto e = composition.begin(); e != composition.end(); ++e)
        if (!referenced.count(e.key())) roots.push_back(e.key());
    if (roots.size() != 1)
        ctx.fail("/composition", roots.empty() ? "no root entry (every entry is listed by another)"
                                               : "more than one root entry ('" + roots[0] + "', '" + roots[1] + "')");
    const std::string rootId = roots[0];
    const std::string rp = "/composition/" + key(rootId);
    const json& rootEntry = composition[rootId];

    Scene scene;
    scene.name = root.contains("name") && root["name"].is_string() ? root["name"].get<std::string>() : label;
    const uint32_t node = uint32_t(scene.addNode(rootId, -1, packColor(80, 130, 220)));
    Packer packer(scene);
    std::vector<PackRequest> requests;
    std::map<std::string, uint32_t> templateOf;
    std::map<std::string, const PlasmaIngredient*> known;
    for (const auto& ing : bloodPlasmaRecipe()) known[ing.name] = &ing;
    long long total = 0;
    uint32_t seed = 1;

    if (rootEntry.contains("regions")) {
        const json& regions = rootEntry["regions"];
        for (auto r = regions.begin(); r != regions.end(); ++r) {
            const std::string regionPtr = rp + "/regions/" + key(r.key());
            if (!r->is_array()) ctx.fail(regionPtr, "expected an array");
            if (r.key() != "interior")
                ctx.fail(regionPtr, "region '" + r.key() + "' is not supported yet (only 'interior' of the bounding box)");
            for (size_t i = 0; i < r->size(); ++i) {
                const json& item = (*r)[i];
                const std::string ip = regionPtr + "/" + std::to_string(i);
                if (item.is_string())
                    ctx.fail(ip, "compartment '" + item.get<std::string>() +
                                     "' (with its own geometry) is not supported yet");
                if (!item.is_object() || !item.contains("object") || !item["object"].is_string())
                    ctx.fail(ip, "expected {\"object\": name, \"count\": n}");
                const std::string name = item["object"].get<std::string>();
                if (!objects.contains(name)) ctx.fail(ip + "/object", "unknown object '" + name + "'");
                long long count = 0;
                if (item.contains("count")) {
                    const json& c = item["count"];
                    if (!c.is_number_integer() || c.get<long long>() < 0)
                        ctx.fail(ip + "/count", "expected an integer >= 0");
                    count = c.get<long long>();
                }
                total += count;
                if (total > kMaxRecipeMolecules)
                    ctx.fail(ip + "/count", "the recipe asks for more than the limit of " +
                                                std::to_string(kMaxRecipeMolecules) + " molecules");
                if (!templateOf.count(name)) {
                    std::set<std::string> seen;
                    const json obj = resolveObject(ctx, objects, name, seen);
                    const std::string op = "/objects/" + key(name);
                    const auto k = known.find(name);
                    ProceduralSpec spec;
                    spec.seed = seed++;
                    spec.atomVolume = options.atomVolume;
                    spec.roughness = 2.5 * std::max(1.0, std::cbrt(options.atomVolume / kHeavyAtomVolume));
                    if (obj.contains("radius") && !obj["radius"].is_null()) {
                        const double radius = ctx.number(obj["radius"], op + "/radius");
                        if (!(radius > 0.0) || radius > 1e4) ctx.fail(op + "/radius", "must lie in (0, 1e4] Å");
                        spec.massDa = 4.0 / 3.0 * 3.141592653589793 * radius * radius * radius * kProteinDensity /
                                      (kDaltonGrams * 1e24);
                    } else if (k != known.end()) {
                        spec.massDa = k->second->massDa;
                        spec.shape = k->second->shape;
                        spec.subunits = k->second->subunits;
                        spec.length = k->second->length;
                        spec.density = k->second->density;
                    } else {
                        ctx.fail(op, "no size for a stand-in: give 'radius' (Å); its atomic structure is not available "
                                     "locally");
                    }
                    spec.color = colorOf(ctx, obj.value("color", json()), op + "/color",
                                         k != known.end() ? k->second->color : packColor(200, 200, 200));
                    try {
                        validate(spec);
                    } catch (const std::invalid_argument& e) {
                        ctx.fail(op, e.what());
                    }
                    scene.templates.push_back(makeProceduralMolecule(name, spec));
                    templateOf[name] = uint32_t(scene.templates.size() - 1);
                }
                PackRequest req;
                req.templateIndex = templateOf[name];
                req.node = node;
                req.count = int(count);
                req.volume = boxVolume(lo, hi);
                req.containment = Containment::Centre; // centres in the box, as cellPACK counts them
                req.attempts = 200;
                req.tolerance = 2.0;
                requests.push_back(req);
            }
        }
    }
    Rng rng(options.seed);
    const auto out = packer.pack(requests, rng);
    if (counts) {
        counts->clear();
        for (const auto& o : out) counts->push_back({scene.templates[o.templateIndex].name, o.requested, o.placed});
    }
    scene.finalize();
    return scene;
}

} // namespace semshade
