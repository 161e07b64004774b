// cellPACK 2.x recipes read, validated and packed into a Scene (CellpackRecipe.hpp).
#include "scene/CellpackRecipe.hpp"

#include "io/InputFile.hpp"
#include "io/OneLine.hpp"
#include "io/Progress.hpp"
#include "scene/HivScene.hpp"
#include "scene/Packer.hpp"
#include "scene/ProceduralMolecule.hpp"
#include "scene/RecipeStandIns.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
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
        if (c == '~')
            out += "~0";
        else if (c == '/')
            out += "~1";
        else
            out += c;
    }
    return out;
}

// An object with its `inherit` chain merged (own fields win).
json resolveObject(const Ctx& ctx, const json& objects, const std::string& name,
                   std::set<std::string>& seen) {
    const std::string ptr = "/objects/" + key(name);
    const auto it = objects.find(name);
    if (it == objects.end()) ctx.fail(ptr, "unknown object '" + name + "'");
    if (!it->is_object()) ctx.fail(ptr, "expected an object");
    if (!seen.insert(name).second) ctx.fail(ptr + "/inherit", "inherit cycle through '" + name + "'");
    json merged = json::object();
    if (it->contains("inherit") && (*it)["inherit"].is_string())
        merged = resolveObject(ctx, objects, (*it)["inherit"].get<std::string>(), seen);
    for (auto f = it->begin(); f != it->end(); ++f)
        merged[f.key()] = f.value();
    return merged;
}

PackedColor colorOf(const Ctx& ctx, const json& c, const std::string& ptr, PackedColor fallback) {
    if (c.is_null()) return fallback;
    if (!c.is_array() || c.size() < 3) ctx.fail(ptr, "expected [r, g, b] in 0–1");
    uint8_t v[3];
    for (int i = 0; i < 3; ++i) {
        double x = ctx.number(c[size_t(i)], ptr + "/" + std::to_string(i));
        if (x < 0.0 || x > 1.0)
            ctx.fail(ptr + "/" + std::to_string(i), "colour components must lie in [0, 1]");
        v[i] = uint8_t(std::lround(x * 255.0));
    }
    return packColor(v[0], v[1], v[2]);
}

} // namespace

bool isCellpackRecipe(const json& root) {
    return root.is_object() && (root.contains("format_version") || root.contains("composition"));
}

namespace {

/// A placed compartment: the root's bounding box (radius < 0) or a sphere.
struct Compartment {
    int node = 0;
    glm::dvec3 centre{0.0};
    double radius = -1.0;
    std::vector<size_t> children;
    int surfaceNode = -1; ///< "NAME/surface", made for the first surface ingredient
};

/// An ingredient entry waiting for every compartment to be placed (interiors subtract them).
struct Ingredient {
    std::string object;
    uint32_t templateIndex = 0; ///< set by makeTemplates()
    size_t compartment = 0;
    bool surface = false;
    int count = 0;
    std::string pointer; ///< JSON path of the ingredient, for "placed N of M" messages
};

class RecipeBuilder {
  public:
    RecipeBuilder(const Ctx& ctx, const json& objects, const json& composition, const RecipeOptions& options,
                  Scene& scene, glm::dvec3 lo, glm::dvec3 hi)
        : ctx_(ctx), objects_(objects), composition_(composition), options_(options), scene_(scene), lo_(lo),
          hi_(hi), placeRng_(options.seed ^ 0xC0FFEEull), seed_(options.firstStandInSeed) {}

    /// Reads entry `id` (placed as compartment `index`) and, recursively, its compartments.
    void readEntry(const std::string& id, size_t index, int depth) {
        const std::string ep = "/composition/" + key(id);
        const json& entry = composition_[id];
        if (!entry.contains("regions")) return;
        const json& regions = entry["regions"];
        for (auto r = regions.begin(); r != regions.end(); ++r) {
            const std::string regionPtr = ep + "/regions/" + key(r.key());
            if (!r->is_array()) ctx_.fail(regionPtr, "expected an array");
            const bool surface = r.key() == "surface";
            if (!surface && r.key() != "interior")
                ctx_.fail(regionPtr, "region '" + r.key() + "' is not supported (interior, surface)");
            if (surface && comps_[index].radius < 0.0)
                ctx_.fail(regionPtr,
                          "the bounding box has no surface (surface regions belong to compartments)");
            for (size_t i = 0; i < r->size(); ++i) {
                const json& item = (*r)[i];
                const std::string ip = regionPtr + "/" + std::to_string(i);
                if (item.is_string()) {
                    const std::string child = item.get<std::string>();
                    if (!composition_.contains(child))
                        ctx_.fail(ip, "unknown composition entry '" + child + "'");
                    const json& ce = composition_[child];
                    if (ce.contains("regions")) {
                        if (surface) ctx_.fail(ip, "compartment '" + child + "' cannot sit on a surface");
                        placeCompartments(child, ip, index, depth + 1);
                    } else {
                        addIngredient(ce, "/composition/" + key(child), index, surface);
                    }
                } else {
                    addIngredient(item, ip, index, surface);
                }
            }
        }
    }

    void addRoot(int node) { comps_.push_back({node, 0.5 * (lo_ + hi_), -1.0, {}, -1}); }

    /// The stand-ins' molecules, one template per object in order of first use. Apart from
    /// reading, as building the atoms is most of a recipe's cost and readFlatRecipe needs none.
    void makeTemplates() {
        for (Ingredient& ing : ingredients_) {
            auto it = templateOf_.find(ing.object);
            if (it == templateOf_.end()) {
                scene_.templates.push_back(makeProceduralMolecule(ing.object, specOf_.at(ing.object)));
                it = templateOf_.emplace(ing.object, uint32_t(scene_.templates.size() - 1)).first;
            }
            ing.templateIndex = it->second;
        }
    }

    /// The ingredients of a recipe whose root holds no compartments, in recipe order.
    std::vector<RecipeIngredient> flatIngredients() const {
        if (comps_.size() > 1) ctx_.fail("/composition", "expected a recipe without compartments");
        std::vector<RecipeIngredient> out;
        for (const Ingredient& ing : ingredients_)
            out.push_back({ing.object, ing.count, specOf_.at(ing.object)});
        return out;
    }

    /// One pack over every ingredient of every compartment.
    std::vector<PackOutcome> pack(std::vector<std::string>* compartmentOfRequest, ProgressStep* progress) {
        Packer packer(scene_);
        std::vector<PackRequest> requests;
        for (const Ingredient& ing : ingredients_) {
            Compartment& c = comps_[ing.compartment];
            PackRequest req;
            req.templateIndex = ing.templateIndex;
            req.count = ing.count;
            req.attempts = 200;
            req.giveUpAfter = kRecipeGiveUpCopies;
            req.tolerance = 2.0;
            if (ing.surface) {
                if (c.surfaceNode < 0)
                    c.surfaceNode = scene_.addNode("surface", c.node, scene_.nodes[size_t(c.node)].color);
                req.node = uint32_t(c.surfaceNode);
                // Centres on the membrane (within kRecipeSurfaceTolerance), +z along the normal.
                req.volume = shellVolume(c.centre, std::max(0.0, c.radius - kRecipeSurfaceTolerance),
                                         c.radius + kRecipeSurfaceTolerance);
                req.containment = Containment::Centre;
                req.orientation = Orientation::Radial;
                req.centre = c.centre;
            } else {
                req.node = uint32_t(c.node);
                VolumePtr v = c.radius < 0.0 ? boxVolume(lo_, hi_) : sphereVolume(c.centre, c.radius);
                for (const size_t k : c.children)
                    v = subtractVolume(v, sphereVolume(comps_[k].centre, comps_[k].radius));
                req.volume = v;
                // The bounding box without compartments counts centres, as cellPACK does; a
                // compartment (or a box holding some) keeps molecules wholly inside, clear of
                // the compartments within.
                req.containment =
                    c.radius < 0.0 && c.children.empty() ? Containment::Centre : Containment::Whole;
            }
            requests.push_back(req);
            if (compartmentOfRequest) compartmentOfRequest->push_back(scene_.path(int(req.node)));
        }
        Rng rng(options_.seed);
        return packer.pack(requests, rng, progress, !options_.allowPartial);
    }

    /// The ingredients that did not all fit, as "'name' in NODE N of M (path)": those that gave up
    /// first, then the rest in recipe order. Throws for the first unless a partial pack is allowed.
    std::vector<std::string> shortfalls(const std::vector<PackOutcome>& out) const {
        std::vector<std::string> lines;
        // The pack stops at the first ingredient that gives up, so the others may be short only
        // because it stopped: name the one that found no room.
        std::vector<size_t> order(out.size());
        std::iota(order.begin(), order.end(), size_t(0));
        std::stable_partition(order.begin(), order.end(), [&](size_t i) { return out[i].gaveUp; });
        for (const size_t i : order) {
            if (out[i].placed >= out[i].requested) continue;
            const Ingredient& ing = ingredients_[i];
            const std::string what = "'" + io::oneLine(scene_.templates[ing.templateIndex].name) + "' in " +
                                     io::oneLine(scene_.path(int(out[i].node)));
            if (!options_.allowPartial)
                ctx_.fail(ing.pointer + "/count",
                          "no room for " + what + ": the packer gave up after " +
                              formatCount(uint64_t(out[i].placed)) + " of " +
                              formatCount(uint64_t(out[i].requested)) +
                              " (lower the count, or load the recipe as FILE?partial=1 to keep what fits)");
            lines.push_back(what + " " + formatCount(uint64_t(out[i].placed)) + " of " +
                            formatCount(uint64_t(out[i].requested)) + " (" + ing.pointer + "/count)");
        }
        return lines;
    }

    std::vector<RecipeCompartment> compartments() const {
        std::vector<RecipeCompartment> out;
        for (const Compartment& c : comps_)
            out.push_back({scene_.path(c.node), c.centre, c.radius});
        return out;
    }

  private:
    /// Places the `count` copies of compartment entry `id` inside compartment `parent`.
    void placeCompartments(const std::string& id, const std::string& ip, size_t parent, int depth) {
        const std::string ep = "/composition/" + key(id);
        if (depth > kMaxRecipeDepth)
            ctx_.fail(ip, "compartments nest deeper than the limit of " + std::to_string(kMaxRecipeDepth));
        if (!readIds_.insert(id).second)
            ctx_.fail(ip, "compartment '" + id + "' is listed twice (or inside itself)");
        const json& entry = composition_[id];
        if (!entry.contains("object") || !entry["object"].is_string())
            ctx_.fail(ip, "compartment '" + id + "' needs an 'object' naming its geometry");
        const std::string objName = entry["object"].get<std::string>();
        if (!objects_.contains(objName)) ctx_.fail(ep + "/object", "unknown object '" + objName + "'");
        std::set<std::string> seen;
        const json obj = resolveObject(ctx_, objects_, objName, seen);
        const std::string op = "/objects/" + key(objName);
        if (!obj.contains("radius") || obj["radius"].is_null())
            ctx_.fail(ip,
                      "compartment '" + id + "': object '" + objName +
                          "' has no 'radius' (spherical compartments only; mesh geometry is not supported)");
        const double radius = ctx_.number(obj["radius"], op + "/radius");
        if (!(radius > 0.0) || radius > 1e6)
            ctx_.fail(op + "/radius", "a compartment radius must lie in (0, 1e6] Å");
        long long count = 1;
        if (entry.contains("count")) {
            const json& c = entry["count"];
            if (!c.is_number_integer() || c.get<long long>() < 1)
                ctx_.fail(ep + "/count", "expected an integer >= 1");
            count = c.get<long long>();
        }
        if (count > kMaxRecipeCompartments - (long long)comps_.size())
            ctx_.fail(ep + "/count",
                      "more than the limit of " + std::to_string(kMaxRecipeCompartments) + " compartments");
        const PackedColor colour =
            colorOf(ctx_, obj.value("color", json()), op + "/color", packColor(160, 160, 160));
        for (long long k = 0; k < count; ++k) {
            const Compartment& p = comps_[parent];
            glm::dvec3 centre;
            if (!findPlace(parent, radius, centre))
                ctx_.fail(ip, "compartment '" + id + "' (radius " + std::to_string(radius) + " Å, copy " +
                                  std::to_string(k + 1) + " of " + std::to_string(count) +
                                  ") does not fit in '" + scene_.path(p.node) +
                                  "' beside its other compartments");
            const std::string name = count == 1 ? id : id + " " + std::to_string(k + 1);
            const int node = scene_.addNode(name, p.node, colour);
            comps_.push_back({node, centre, radius, {}, -1});
            const size_t index = comps_.size() - 1;
            comps_[parent].children.push_back(index);
            readEntry(id, index, depth);
        }
    }

    /// A centre for a sphere of `radius` wholly inside compartment `parent`, clear of its other
    /// compartments: rejection sampling from the parent's own stream.
    bool findPlace(size_t parent, double radius, glm::dvec3& centre) {
        const Compartment& p = comps_[parent];
        for (int attempt = 0; attempt < 500; ++attempt) {
            if (p.radius < 0.0) {
                for (int a = 0; a < 3; ++a) {
                    if (hi_[a] - lo_[a] < 2.0 * radius) return false;
                    centre[a] = placeRng_.uniform(lo_[a] + radius, hi_[a] - radius);
                }
            } else {
                if (radius > p.radius) return false;
                centre = p.centre +
                         placeRng_.unitVector() * ((p.radius - radius) * std::cbrt(placeRng_.uniform()));
            }
            bool clear = true;
            for (const size_t s : p.children)
                clear = clear && glm::length(centre - comps_[s].centre) >= radius + comps_[s].radius;
            if (clear) return true;
        }
        return false;
    }

    void addIngredient(const json& item, const std::string& ip, size_t compartment, bool surface) {
        if (!item.is_object() || !item.contains("object") || !item["object"].is_string())
            ctx_.fail(ip, "expected {\"object\": name, \"count\": n}");
        const std::string name = item["object"].get<std::string>();
        if (!objects_.contains(name)) ctx_.fail(ip + "/object", "unknown object '" + name + "'");
        long long count = 0;
        if (item.contains("count")) {
            const json& c = item["count"];
            if (!c.is_number_integer() || c.get<long long>() < 0)
                ctx_.fail(ip + "/count", "expected an integer >= 0");
            count = c.get<long long>();
        }
        if (count > options_.maxMolecules - total_) // before adding: no overflow for huge counts
            ctx_.fail(ip + "/count", "the recipe asks for more than the limit of " +
                                         std::to_string(options_.maxMolecules) + " molecules");
        total_ += count;
        standInFor(name);
        ingredients_.push_back({name, 0, compartment, surface, int(count), ip});
    }

    /// The stand-in of object `name` (read, validated and given the next seed on first use).
    const ProceduralSpec& standInFor(const std::string& name) {
        if (const auto it = specOf_.find(name); it != specOf_.end()) return it->second;
        std::set<std::string> seen;
        const json obj = resolveObject(ctx_, objects_, name, seen);
        const std::string op = "/objects/" + key(name);
        const ProceduralSpec* known = knownStandIn(name);
        // Size: the object's radius, else its own stand-in, else the built-in recipe's.
        ProceduralSpec spec;
        if (obj.contains("radius") && !obj["radius"].is_null()) {
            const double radius = ctx_.number(obj["radius"], op + "/radius");
            if (!(radius > 0.0) || radius > 1e4) ctx_.fail(op + "/radius", "must lie in (0, 1e4] Å");
            spec.massDa = 4.0 / 3.0 * 3.141592653589793 * radius * radius * radius * kProteinDensity /
                          (kDaltonGrams * 1e24);
        } else if (obj.contains("stand_in")) {
            try {
                spec = readStandIn(obj["stand_in"], op + "/stand_in");
            } catch (const std::invalid_argument& e) {
                throw std::invalid_argument(ctx_.label + ": " + e.what());
            }
        } else if (known) {
            spec.massDa = known->massDa;
            spec.shape = known->shape;
            spec.subunits = known->subunits;
            spec.length = known->length;
            spec.density = known->density;
        } else {
            ctx_.fail(
                op,
                "no size for a stand-in: give 'radius' (Å) or 'stand_in' {mass_da, shape, ...}; its atomic "
                "structure is not available locally");
        }
        spec.seed = seed_++;
        spec.atomVolume = options_.atomVolume;
        spec.roughness = 2.5 * std::max(1.0, std::cbrt(options_.atomVolume / kHeavyAtomVolume));
        spec.color = colorOf(ctx_, obj.value("color", json()), op + "/color",
                             known ? known->color : packColor(200, 200, 200));
        try {
            validate(spec);
        } catch (const std::invalid_argument& e) {
            ctx_.fail(op, e.what());
        }
        return specOf_.emplace(name, spec).first->second;
    }

    const Ctx& ctx_;
    const json& objects_;
    const json& composition_;
    const RecipeOptions& options_;
    Scene& scene_;
    glm::dvec3 lo_, hi_;
    Rng placeRng_;
    std::vector<Compartment> comps_;
    std::vector<Ingredient> ingredients_;
    std::map<std::string, ProceduralSpec> specOf_;
    std::map<std::string, uint32_t> templateOf_;
    std::set<std::string> readIds_;
    long long total_ = 0;
    uint32_t seed_;
};

} // namespace

static Scene packRecipe(const json& root, const std::string& label, const RecipeOptions& options,
                        std::vector<RecipeCount>* counts, std::vector<RecipeCompartment>* compartments);

Scene packCellpackRecipe(const json& root, const std::string& label, const RecipeOptions& options,
                         std::vector<RecipeCount>* counts, std::vector<RecipeCompartment>* compartments) {
    return io::oneLineErrors([&] { return packRecipe(root, label, options, counts, compartments); });
}

namespace {

/// What every recipe needs before its entries are read.
struct RecipeFrame {
    glm::dvec3 lo{0.0}, hi{0.0}; ///< the bounding box
    std::string rootId;          ///< the composition entry no other entry lists
};

RecipeFrame readFrame(const json& root, const Ctx& ctx) {
    if (root.contains("format_version")) {
        const json& fv = root["format_version"];
        const std::string v = fv.is_string() ? fv.get<std::string>() : fv.dump();
        if (v.empty() || v[0] != '2')
            ctx.fail("/format_version",
                     "unsupported cellPACK format '" + io::quoteForMessage(v) + "' (this reader knows 2.x)");
    }
    for (const char* k : {"objects", "composition"})
        if (!root.contains(k) || !root[k].is_object())
            ctx.fail("", std::string("a recipe needs an object '") + k + "'");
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
        // The packer's hash grid indexes cells with 32-bit integers.
        if (std::abs(lo[i]) > 1e9 || std::abs(hi[i]) > 1e9)
            ctx.fail("/bounding_box", "coordinates beyond ±1e9 Å are refused");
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
        ctx.fail("/composition", roots.empty()
                                     ? "no root entry (every entry is listed by another)"
                                     : "more than one root entry ('" + roots[0] + "', '" + roots[1] + "')");
    return {lo, hi, roots[0]};
}

} // namespace

RecipeContents readFlatRecipe(const json& root, const std::string& label, const RecipeOptions& options) {
    return io::oneLineErrors([&] {
        const Ctx ctx{label};
        const RecipeFrame frame = readFrame(root, ctx);
        Scene scratch; // holds the root node only: no molecules are made
        RecipeBuilder builder(ctx, root["objects"], root["composition"], options, scratch, frame.lo,
                              frame.hi);
        builder.addRoot(scratch.addNode(frame.rootId, -1, packColor(80, 130, 220)));
        builder.readEntry(frame.rootId, 0, 0);
        RecipeContents out;
        out.name =
            root.contains("name") && root["name"].is_string() ? root["name"].get<std::string>() : label;
        out.boundsMin = frame.lo;
        out.boundsMax = frame.hi;
        out.ingredients = builder.flatIngredients();
        return out;
    });
}

static Scene packRecipe(const json& root, const std::string& label, const RecipeOptions& options,
                        std::vector<RecipeCount>* counts, std::vector<RecipeCompartment>* compartments) {
    const Ctx ctx{label};
    const RecipeFrame frame = readFrame(root, ctx);
    const std::string& rootId = frame.rootId;
    Scene scene;
    scene.name = root.contains("name") && root["name"].is_string() ? root["name"].get<std::string>() : label;
    // The stand-ins' atoms take as long as the packing: the step covers both.
    ProgressStep step =
        startStep(options.progress, "packing recipe " + io::oneLine(scene.name), 0, "molecules");
    RecipeBuilder builder(ctx, root["objects"], root["composition"], options, scene, frame.lo, frame.hi);
    builder.addRoot(scene.addNode(rootId, -1, packColor(80, 130, 220)));
    builder.readEntry(rootId, 0, 0);
    builder.makeTemplates();
    std::vector<std::string> compartmentOf;
    const auto out = builder.pack(&compartmentOf, &step);
    long long requested = 0, placed = 0;
    for (const PackOutcome& o : out)
        requested += o.requested, placed += o.placed;
    // Before done(): a refused recipe ends its step as failed, so the error is the only line.
    const std::vector<std::string> short_ = builder.shortfalls(out);
    step.done(formatCount(uint64_t(placed)) + " of " + formatCount(uint64_t(requested)) +
              " molecules placed");
    if (!short_.empty()) {
        std::string line = "recipe " + label + ": placed " + formatCount(uint64_t(placed)) + " of " +
                           formatCount(uint64_t(requested)) + " molecules (partial=1); short: " + short_[0];
        if (short_.size() > 1) line += " and " + std::to_string(short_.size() - 1) + " more ingredients";
        scene.warnings.push_back(line);
    }
    if (counts) {
        counts->clear();
        for (size_t i = 0; i < out.size(); ++i)
            counts->push_back({scene.templates[out[i].templateIndex].name, out[i].requested, out[i].placed,
                               compartmentOf[i]});
    }
    if (compartments) *compartments = builder.compartments();
    scene.frameProjectedBounds = true; // a recipe's column fills the view, not its bounding sphere
    scene.finalize();
    return scene;
}

} // namespace semshade
