// Scene files: reading and writing the versioned JSON format (SceneFile.hpp).
#include "scene/SceneFile.hpp"

#include "io/AtomicFile.hpp"
#include "io/InputFile.hpp"
#include "io/OneLine.hpp"
#include "io/Progress.hpp"
#include "scene/CellpackRecipe.hpp"
#include "scene/ProceduralMolecule.hpp"
#include "scene/StructureImport.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace semshade {
namespace {

using json = nlohmann::json;

class Reader {
  public:
    explicit Reader(std::string label) : label_(std::move(label)) {}

    [[noreturn]] void fail(const std::string& ptr, const std::string& what) const {
        // The pointer holds the file's keys, any length (fuzz_scene: a 400-byte key): cut it.
        throw std::invalid_argument(
            label_ + ": " + (ptr.empty() ? std::string("/") : io::quoteForMessage(ptr, 120)) + ": " + what);
    }

    static std::string typeName(const json& j) {
        if (j.is_null()) return "null";
        if (j.is_boolean()) return "a boolean";
        if (j.is_number()) return "a number";
        if (j.is_string()) return "a string";
        if (j.is_array()) return "an array";
        return "an object";
    }

    void expectObject(const json& j, const std::string& ptr) const {
        if (!j.is_object()) fail(ptr, "expected an object, got " + typeName(j));
    }
    const json& requireArray(const json& obj, const char* key, const std::string& ptr) const {
        const auto it = obj.find(key);
        if (it == obj.end()) fail(ptr, std::string("missing required key '") + key + "'");
        if (!it->is_array()) fail(ptr + "/" + key, "expected an array, got " + typeName(*it));
        return *it;
    }
    void checkKeys(const json& obj, const std::string& ptr, std::initializer_list<const char*> known) const {
        for (auto it = obj.begin(); it != obj.end(); ++it) {
            bool ok = false;
            for (const char* k : known)
                ok = ok || it.key() == k;
            if (ok) continue;
            std::string list;
            for (const char* k : known)
                list += std::string(list.empty() ? "" : ", ") + k;
            fail(ptr + "/" + it.key(), "unknown key (known: " + list + ")");
        }
    }
    double number(const json& j, const std::string& ptr) const {
        if (!j.is_number()) fail(ptr, "expected a number, got " + typeName(j));
        const double v = j.get<double>();
        if (!std::isfinite(v)) fail(ptr, "must be finite");
        return v;
    }
    std::string string(const json& j, const std::string& ptr) const {
        if (!j.is_string()) fail(ptr, "expected a string, got " + typeName(j));
        return j.get<std::string>();
    }
    int64_t integer(const json& j, const std::string& ptr, int64_t lo, int64_t hi) const {
        if (!j.is_number_integer()) fail(ptr, "expected an integer, got " + typeName(j));
        const int64_t v = j.is_number_unsigned()
                              ? int64_t(std::min<uint64_t>(j.get<uint64_t>(), uint64_t(INT64_MAX)))
                              : j.get<int64_t>();
        if (v < lo || v > hi)
            fail(ptr, "must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
        return v;
    }
    glm::dvec3 vec3(const json& j, const std::string& ptr) const {
        if (!j.is_array() || j.size() != 3) fail(ptr, "expected [x, y, z]");
        return {number(j[0], ptr + "/0"), number(j[1], ptr + "/1"), number(j[2], ptr + "/2")};
    }
    PackedColor color(const json& j, const std::string& ptr) const {
        if (j.is_string()) {
            const std::string s = j.get<std::string>();
            const bool shapeOk =
                (s.size() == 7 || s.size() == 9) && s[0] == '#' &&
                std::all_of(s.begin() + 1, s.end(), [](char c) { return std::isxdigit((unsigned char)c); });
            if (!shapeOk) fail(ptr, "colour '" + s + "' is not #rrggbb or #rrggbbaa");
            const auto byte = [&](size_t at) { return uint8_t(std::stoul(s.substr(at, 2), nullptr, 16)); };
            return packColor(byte(1), byte(3), byte(5), s.size() == 9 ? byte(7) : 255);
        }
        if (j.is_array() && (j.size() == 3 || j.size() == 4)) {
            uint8_t c[4] = {0, 0, 0, 255};
            for (size_t i = 0; i < j.size(); ++i) {
                const double v = number(j[i], ptr + "/" + std::to_string(i));
                if (v < 0.0 || v > 1.0)
                    fail(ptr + "/" + std::to_string(i), "colour components must lie in [0, 1]");
                c[i] = uint8_t(std::lround(v * 255.0));
            }
            return packColor(c[0], c[1], c[2], c[3]);
        }
        fail(ptr, "expected a colour: \"#rrggbb\", \"#rrggbbaa\" or [r, g, b(, a)] in [0, 1]");
    }

  private:
    std::string label_;
};

void parseCompartments(const Reader& rd, Scene& scene, const json& list, const std::string& ptr, int parent,
                       int depth) {
    if (depth > kMaxSceneDepth)
        rd.fail(ptr, "compartments nest deeper than the limit of " + std::to_string(kMaxSceneDepth));
    std::vector<std::string> names;
    for (size_t i = 0; i < list.size(); ++i) {
        const std::string p = ptr + "/" + std::to_string(i);
        const json& c = list[i];
        rd.expectObject(c, p);
        rd.checkKeys(c, p, {"name", "color", "children"});
        const auto nameIt = c.find("name");
        if (nameIt == c.end()) rd.fail(p, "missing required key 'name'");
        const std::string name = rd.string(*nameIt, p + "/name");
        if (name.empty()) rd.fail(p + "/name", "compartment name is empty");
        if (name.find('/') != std::string::npos)
            rd.fail(p + "/name", "compartment name '" + name + "' contains '/'");
        if (std::find(names.begin(), names.end(), name) != names.end())
            rd.fail(p + "/name", "duplicate compartment name '" + name + "' under the same parent");
        names.push_back(name);
        if (scene.nodes.size() >= kMaxSceneCompartments)
            rd.fail(p, "more than the limit of " + std::to_string(kMaxSceneCompartments) + " compartments");
        const PackedColor col =
            c.contains("color") ? rd.color(c["color"], p + "/color") : packColor(200, 200, 200);
        const int node = scene.addNode(name, parent, col);
        if (c.contains("children")) {
            const json& ch = c["children"];
            if (!ch.is_array()) rd.fail(p + "/children", "expected an array, got " + Reader::typeName(ch));
            parseCompartments(rd, scene, ch, p + "/children", node, depth + 1);
        }
    }
}

MoleculeTemplate parseProcedural(const Reader& rd, const std::string& name, const json& j,
                                 const std::string& p) {
    rd.expectObject(j, p);
    rd.checkKeys(
        j, p,
        {"mass_da", "seed", "shape", "subunits", "length", "density", "atom_volume", "roughness", "color"});
    ProceduralSpec s;
    if (!j.contains("mass_da")) rd.fail(p, "missing required key 'mass_da'");
    s.massDa = rd.number(j["mass_da"], p + "/mass_da");
    if (!(s.massDa > 0.0)) rd.fail(p + "/mass_da", "must be > 0");
    if (s.massDa > kMaxProceduralMassDa) rd.fail(p + "/mass_da", "exceeds the limit of 1e8 Da");
    if (j.contains("seed")) s.seed = uint32_t(rd.integer(j["seed"], p + "/seed", 0, 0xffffffffll));
    if (j.contains("shape")) {
        try {
            s.shape = parseMoleculeShape(rd.string(j["shape"], p + "/shape"));
        } catch (const std::invalid_argument& e) {
            if (std::string(e.what()).rfind("unknown shape", 0) != 0) throw;
            rd.fail(p + "/shape", e.what());
        }
    }
    if (j.contains("subunits")) s.subunits = int(rd.integer(j["subunits"], p + "/subunits", 0, 64));
    const std::pair<const char*, double*> fields[] = {{"length", &s.length},
                                                      {"density", &s.density},
                                                      {"atom_volume", &s.atomVolume},
                                                      {"roughness", &s.roughness}};
    for (const auto& [key, field] : fields)
        if (j.contains(key)) *field = rd.number(j[key], p + "/" + key);
    if (j.contains("color")) s.color = rd.color(j["color"], p + "/color");
    try {
        validate(s);
    } catch (const std::invalid_argument& e) {
        const std::string what = e.what();
        const std::string field = what.substr(0, what.find(' '));
        rd.fail(j.contains(field) ? p + "/" + field : p, what);
    }
    return makeProceduralMolecule(name, s);
}

/// "structure": {"path": "x.cif", "chains": ["A"], "model": 1}: a PDB/mmCIF file read by
/// StructureImport (a relative path is taken from the scene file's folder).
MoleculeTemplate parseStructure(const Reader& rd, const std::string& name, const json& t,
                                const std::string& p, const std::string& label) {
    const json& j = t["structure"];
    const std::string sp = p + "/structure";
    rd.expectObject(j, sp);
    rd.checkKeys(j, sp, {"path", "chains", "model"});
    for (const char* k : {"colors", "element", "elements"})
        if (t.contains(k))
            rd.fail(p + "/" + k,
                    "not used with 'structure' (elements come from the file; 'color' recolours)");
    if (!j.contains("path")) rd.fail(sp, "missing required key 'path'");
    std::filesystem::path file = rd.string(j["path"], sp + "/path");
    if (file.empty()) rd.fail(sp + "/path", "empty path");
    if (file.is_relative()) file = std::filesystem::path(label).parent_path() / file;
    if (!isStructureFilePath(file))
        rd.fail(sp + "/path", "not a structure file (.pdb, .ent, .cif, .mmcif, optionally .gz)");
    std::vector<std::string> chains;
    if (j.contains("chains")) {
        if (!j["chains"].is_array() || j["chains"].empty())
            rd.fail(sp + "/chains", "expected a non-empty array of chain names");
        for (size_t i = 0; i < j["chains"].size(); ++i)
            chains.push_back(rd.string(j["chains"][i], sp + "/chains/" + std::to_string(i)));
    }
    const int model = j.contains("model") ? int(rd.integer(j["model"], sp + "/model", 1, 1'000'000)) : 1;
    MoleculeTemplate m;
    try {
        m = importStructureTemplate(file.string(), name, chains, model);
    } catch (const std::invalid_argument& e) {
        rd.fail(sp, e.what());
    }
    if (m.atoms.size() > kMaxTemplateSpheres)
        rd.fail(sp, std::to_string(m.atoms.size()) + " atoms, more than the limit of " +
                        std::to_string(kMaxTemplateSpheres) + " per template");
    if (t.contains("color")) {
        const PackedColor c = rd.color(t["color"], p + "/color");
        for (PackedColor& x : m.colors)
            x = c;
    }
    return m;
}

MoleculeTemplate parseSpheres(const Reader& rd, const std::string& name, const json& t, const std::string& p,
                              size_t& totalSpheres) {
    const json& spheres = t["spheres"];
    const std::string sp = p + "/spheres";
    if (!spheres.is_array())
        rd.fail(sp, "expected an array of [x, y, z, r], got " + Reader::typeName(spheres));
    if (spheres.empty()) rd.fail(sp, "a template needs at least one sphere");
    if (spheres.size() > kMaxTemplateSpheres)
        rd.fail(sp, std::to_string(spheres.size()) + " spheres, more than the limit of " +
                        std::to_string(kMaxTemplateSpheres) + " per template");
    totalSpheres += spheres.size();
    if (totalSpheres > kMaxSceneTemplateSpheres)
        rd.fail(sp, "the templates hold more than the limit of " + std::to_string(kMaxSceneTemplateSpheres) +
                        " spheres");
    MoleculeTemplate m;
    m.name = name;
    m.atoms.reserve(spheres.size());
    for (size_t i = 0; i < spheres.size(); ++i) {
        const json& s = spheres[i];
        const std::string q = sp + "/" + std::to_string(i);
        if (!s.is_array() || s.size() != 4) rd.fail(q, "expected [x, y, z, radius]");
        float v[4];
        for (int k = 0; k < 4; ++k) {
            if (!s[k].is_number())
                rd.fail(q + "/" + std::to_string(k), "expected a number, got " + Reader::typeName(s[k]));
            const double d = s[k].get<double>();
            if (!std::isfinite(d) || std::abs(d) > kMaxSceneCoordinate)
                rd.fail(q + "/" + std::to_string(k), "must be finite (and |value| <= 1e9 Å)");
            v[k] = float(d);
        }
        if (!(v[3] > 0.0f)) rd.fail(q + "/3", "sphere radius must be > 0");
        m.atoms.emplace_back(v[0], v[1], v[2], v[3]);
    }
    const size_t n = m.atoms.size();
    if (t.contains("color") && t.contains("colors")) rd.fail(p, "give 'color' or 'colors', not both");
    if (t.contains("colors")) {
        const json& c = t["colors"];
        if (!c.is_array() || c.size() != n)
            rd.fail(p + "/colors", "expected an array of " + std::to_string(n) + " colours, one per sphere");
        for (size_t i = 0; i < n; ++i)
            m.colors.push_back(rd.color(c[i], p + "/colors/" + std::to_string(i)));
    } else {
        m.colors.assign(n,
                        t.contains("color") ? rd.color(t["color"], p + "/color") : packColor(200, 200, 200));
    }
    if (t.contains("element") && t.contains("elements")) rd.fail(p, "give 'element' or 'elements', not both");
    if (t.contains("elements")) {
        const json& e = t["elements"];
        if (!e.is_array() || e.size() != n)
            rd.fail(p + "/elements",
                    "expected an array of " + std::to_string(n) + " element names, one per sphere");
        for (size_t i = 0; i < n; ++i)
            m.elements.push_back(rd.string(e[i], p + "/elements/" + std::to_string(i)));
    } else if (t.contains("element")) {
        m.elements.assign(n, rd.string(t["element"], p + "/element"));
    }
    return m;
}

// Line and column of a byte offset, for syntax errors.
std::pair<size_t, size_t> lineColumn(const std::string& text, size_t byte) {
    size_t line = 1, col = 1;
    for (size_t i = 0; i < std::min(byte, text.size()); ++i) {
        if (text[i] == '\n')
            ++line, col = 1;
        else
            ++col;
    }
    return {line, col};
}

// ---- writing ----

std::string num(double v) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}
std::string numf(float v) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}
std::string hexColor(PackedColor c) {
    char buf[16];
    const unsigned r = c & 0xff, g = (c >> 8) & 0xff, b = (c >> 16) & 0xff, a = c >> 24;
    if (a == 255)
        std::snprintf(buf, sizeof buf, "\"#%02x%02x%02x\"", r, g, b);
    else
        std::snprintf(buf, sizeof buf, "\"#%02x%02x%02x%02x\"", r, g, b, a);
    return buf;
}
std::string jsonString(const std::string& s) {
    return json(s).dump();
}

void writeCompartments(std::ostringstream& o, const Scene& s, const std::vector<int>& list, int indent) {
    const std::string pad(size_t(indent), ' ');
    o << "[\n";
    for (size_t i = 0; i < list.size(); ++i) {
        const HierarchyNode& n = s.nodes[size_t(list[i])];
        o << pad << "  {\"name\": " << jsonString(n.name) << ", \"color\": " << hexColor(n.color);
        if (!n.children.empty()) {
            o << ", \"children\": ";
            writeCompartments(o, s, n.children, indent + 2);
        }
        o << "}" << (i + 1 < list.size() ? "," : "") << "\n";
    }
    o << pad << "]";
}

} // namespace

/// parseSceneJson without the one-line guard.
static Scene parseSceneText(const std::string& text, const std::string& label, ProgressSink* progress,
                            bool allowPartialRecipe);

bool isSceneFilePath(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return ext == ".json";
}

Scene parseSceneJson(const std::string& text, const std::string& label, ProgressSink* progress,
                     bool allowPartialRecipe) {
    return io::oneLineErrors([&] { return parseSceneText(text, label, progress, allowPartialRecipe); });
}

// The document, or a one-line error with line and column (nlohmann's own position, or the
// literal of an out-of-range number).
static json parseJsonReporting(const std::string& text, const std::string& label) {
    try {
        return json::parse(text);
    } catch (const json::parse_error& e) {
        const auto [line, col] = lineColumn(text, e.byte > 0 ? e.byte - 1 : 0);
        // nlohmann: "[json.exception.parse_error.101] parse error at line L, column C: <what>".
        std::string what = e.what();
        const auto column = what.find("column ");
        const auto colon = what.find(": ", column == std::string::npos ? 0 : column);
        if (colon != std::string::npos) what = what.substr(colon + 2);
        throw std::invalid_argument(label + ":" + std::to_string(line) + ":" + std::to_string(col) +
                                    ": not valid JSON (" + io::quoteForMessage(what, 200) + ")");
    } catch (const json::exception& e) {
        // Number overflow (1e999): no position from nlohmann; find the literal it names.
        std::string what = e.what();
        const auto q1 = what.find('\''), q2 = what.rfind('\'');
        std::string where = label;
        if (q1 != std::string::npos && q2 > q1) {
            const auto at = text.find(what.substr(q1 + 1, q2 - q1 - 1));
            if (at != std::string::npos) {
                const auto [line, col] = lineColumn(text, at);
                where += ":" + std::to_string(line) + ":" + std::to_string(col);
            }
        }
        const auto close = what.find("] ");
        throw std::invalid_argument(where + ": not valid JSON (" +
                                    (close == std::string::npos ? what : what.substr(close + 2)) +
                                    "; numbers must be finite)");
    }
}

// /templates: each from exactly one source, the whole set within the sphere limit.
static std::unordered_map<std::string, uint32_t> parseTemplates(const Reader& rd, const json& root,
                                                                const std::string& label, Scene& scene) {
    const json& templates = rd.requireArray(root, "templates", "");
    if (templates.size() > kMaxSceneTemplates)
        rd.fail("/templates", std::to_string(templates.size()) + " templates, more than the limit of " +
                                  std::to_string(kMaxSceneTemplates));
    std::unordered_map<std::string, uint32_t> templateByName;
    size_t totalSpheres = 0;
    for (size_t i = 0; i < templates.size(); ++i) {
        const std::string p = "/templates/" + std::to_string(i);
        const json& t = templates[i];
        rd.expectObject(t, p);
        rd.checkKeys(
            t, p, {"name", "procedural", "spheres", "structure", "color", "colors", "element", "elements"});
        if (!t.contains("name")) rd.fail(p, "missing required key 'name'");
        const std::string name = rd.string(t["name"], p + "/name");
        if (name.empty()) rd.fail(p + "/name", "template name is empty");
        if (templateByName.count(name)) rd.fail(p + "/name", "duplicate template name '" + name + "'");
        const int sources =
            int(t.contains("procedural")) + int(t.contains("spheres")) + int(t.contains("structure"));
        if (sources != 1)
            rd.fail(p, sources == 0 ? "needs one source: 'procedural', 'spheres' or 'structure'"
                                    : "give only one of 'procedural', 'spheres' and 'structure'");
        MoleculeTemplate m;
        if (t.contains("structure")) {
            m = parseStructure(rd, name, t, p, label);
            totalSpheres += m.atoms.size();
            if (totalSpheres > kMaxSceneTemplateSpheres)
                rd.fail(p, "the templates hold more than the limit of " +
                               std::to_string(kMaxSceneTemplateSpheres) + " spheres");
        } else if (t.contains("procedural")) {
            for (const char* k : {"color", "colors", "element", "elements"})
                if (t.contains(k))
                    rd.fail(p + "/" + k, "not used with 'procedural' (give its colour inside 'procedural')");
            m = parseProcedural(rd, name, t["procedural"], p + "/procedural");
            totalSpheres += m.atoms.size();
            if (totalSpheres > kMaxSceneTemplateSpheres)
                rd.fail(p, "the templates hold more than the limit of " +
                               std::to_string(kMaxSceneTemplateSpheres) + " spheres");
        } else {
            m = parseSpheres(rd, name, t, p, totalSpheres);
        }
        templateByName[name] = uint32_t(scene.templates.size());
        scene.templates.push_back(std::move(m));
    }

    return templateByName;
}

// /instances: template and compartment by name, position within ±1e9 Å, unit quaternion.
static void parseInstances(const Reader& rd, const json& root, Scene& scene,
                           const std::unordered_map<std::string, uint32_t>& templateByName,
                           const std::unordered_map<std::string, uint32_t>& nodeByPath) {
    const json& instances = rd.requireArray(root, "instances", "");
    if (instances.size() > kMaxSceneInstances)
        rd.fail("/instances", std::to_string(instances.size()) + " instances, more than the limit of " +
                                  std::to_string(kMaxSceneInstances));
    scene.instances.reserve(instances.size());
    uint64_t atoms = 0;
    for (size_t i = 0; i < instances.size(); ++i) {
        const std::string p = "/instances/" + std::to_string(i);
        const json& j = instances[i];
        rd.expectObject(j, p);
        rd.checkKeys(j, p, {"template", "compartment", "position", "rotation", "color"});
        for (const char* k : {"template", "compartment", "position"})
            if (!j.contains(k)) rd.fail(p, std::string("missing required key '") + k + "'");
        Instance inst;
        const std::string tn = rd.string(j["template"], p + "/template");
        const auto t = templateByName.find(tn);
        if (t == templateByName.end()) rd.fail(p + "/template", "unknown template '" + tn + "'");
        inst.templateIndex = t->second;
        const std::string cp = rd.string(j["compartment"], p + "/compartment");
        const auto c = nodeByPath.find(cp);
        if (c == nodeByPath.end()) rd.fail(p + "/compartment", "unknown compartment '" + cp + "'");
        inst.node = c->second;
        inst.position = rd.vec3(j["position"], p + "/position");
        for (int k = 0; k < 3; ++k)
            if (std::abs(inst.position[k]) > kMaxSceneCoordinate)
                rd.fail(p + "/position/" + std::to_string(k), "|value| must be <= 1e9 Å");
        if (j.contains("rotation")) {
            const json& q = j["rotation"];
            if (!q.is_array() || q.size() != 4)
                rd.fail(p + "/rotation", "expected a quaternion [w, x, y, z]");
            glm::dquat r(rd.number(q[0], p + "/rotation/0"), rd.number(q[1], p + "/rotation/1"),
                         rd.number(q[2], p + "/rotation/2"), rd.number(q[3], p + "/rotation/3"));
            const double len = std::sqrt(r.w * r.w + r.x * r.x + r.y * r.y + r.z * r.z);
            if (!(len > 1e-9)) rd.fail(p + "/rotation", "the quaternion has zero length");
            if (std::abs(len - 1.0) > 1e-12) r = r / len;
            inst.rotation = r;
        }
        if (j.contains("color")) inst.color = rd.color(j["color"], p + "/color");
        atoms += scene.templates[inst.templateIndex].atoms.size();
        if (atoms > kMaxSceneAtoms)
            rd.fail(p,
                    "the instances hold more than the limit of " + std::to_string(kMaxSceneAtoms) + " atoms");
        scene.instances.push_back(inst);
    }
}

Scene parseSceneText(const std::string& text, const std::string& label, ProgressSink* progress,
                     bool allowPartialRecipe) {
    const Reader rd(label);
    io::checkJsonDepth(text, label); // before anything recurses over the tree
    ProgressStep reading = startStep(progress, "reading scene file " + io::oneLine(label));
    const json root = parseJsonReporting(text, label);
    rd.expectObject(root, "");
    if (isCellpackRecipe(root)) {
        reading.done();
        RecipeOptions recipe;
        recipe.progress = progress;
        recipe.allowPartial = allowPartialRecipe;
        return packCellpackRecipe(root, label, recipe);
    }
    if (allowPartialRecipe)
        throw std::invalid_argument(label +
                                    ": partial=1 applies to cellPACK recipes, and this is a scene file");
    rd.checkKeys(root, "", {"version", "name", "compartments", "templates", "instances"});
    if (!root.contains("version"))
        rd.fail("", "missing required key 'version' (this reader knows version 1)");
    if (!root["version"].is_number_integer() || root["version"].get<int64_t>() != kSceneFileVersion)
        rd.fail("/version", "unsupported version " + io::quoteForMessage(root["version"].dump()) +
                                " (this reader knows version 1)");

    Scene scene;
    scene.name = root.contains("name") ? rd.string(root["name"], "/name") : label;
    parseCompartments(rd, scene, rd.requireArray(root, "compartments", ""), "/compartments", -1, 0);
    if (scene.nodes.empty()) rd.fail("/compartments", "a scene needs at least one compartment");
    std::unordered_map<std::string, uint32_t> nodeByPath;
    for (size_t i = 0; i < scene.nodes.size(); ++i)
        nodeByPath[scene.path(int(i))] = uint32_t(i);

    const auto templateByName = parseTemplates(rd, root, label, scene);
    parseInstances(rd, root, scene, templateByName, nodeByPath);
    scene.finalize();
    scene.validate();
    reading.done(formatCount(scene.instances.size()) + " molecules, " + formatCount(scene.atomCount()) +
                 " atoms");
    return scene;
}

Scene readSceneFile(const std::filesystem::path& path, ProgressSink* progress, bool allowPartialRecipe) {
    const std::string text =
        io::oneLineErrors([&] { return io::readInputFile(path, "scene file", kMaxSceneFileBytes); });
    return parseSceneJson(text, path.string(), progress, allowPartialRecipe);
}

std::string sceneToJson(const Scene& s) {
    std::ostringstream o;
    o << "{\n  \"version\": " << kSceneFileVersion << ",\n  \"name\": " << jsonString(s.name) << ",\n";
    std::vector<int> top;
    for (size_t i = 0; i < s.nodes.size(); ++i)
        if (s.nodes[i].parent < 0) top.push_back(int(i));
    o << "  \"compartments\": ";
    writeCompartments(o, s, top, 2);
    // Template names must be unique and non-empty in a file: repeat names get a suffix.
    std::vector<std::string> names(s.templates.size());
    {
        std::unordered_map<std::string, int> seen;
        for (size_t i = 0; i < s.templates.size(); ++i) {
            std::string n =
                s.templates[i].name.empty() ? "template_" + std::to_string(i) : s.templates[i].name;
            while (seen.count(n))
                n += "_" + std::to_string(++seen[n]);
            seen[n] = 0;
            names[i] = jsonString(n);
        }
    }
    o << ",\n  \"templates\": [\n";
    for (size_t ti = 0; ti < s.templates.size(); ++ti) {
        const MoleculeTemplate& t = s.templates[ti];
        o << "    {\"name\": " << names[ti] << ",\n     \"spheres\": [";
        for (size_t i = 0; i < t.atoms.size(); ++i) {
            const auto& a = t.atoms[i];
            o << (i ? "," : "") << (i % 8 == 0 ? "\n      " : " ") << "[" << numf(a.x) << "," << numf(a.y)
              << "," << numf(a.z) << "," << numf(a.w) << "]";
        }
        o << "]";
        const bool oneColor =
            std::all_of(t.colors.begin(), t.colors.end(), [&](PackedColor c) { return c == t.colors[0]; });
        if (!t.colors.empty() && oneColor)
            o << ",\n     \"color\": " << hexColor(t.colors[0]);
        else if (!t.colors.empty()) {
            o << ",\n     \"colors\": [";
            for (size_t i = 0; i < t.colors.size(); ++i)
                o << (i ? "," : "") << (i % 12 == 0 ? "\n      " : "") << hexColor(t.colors[i]);
            o << "]";
        }
        if (t.elements.size() == t.atoms.size() && !t.elements.empty()) {
            const bool oneEl = std::all_of(t.elements.begin(), t.elements.end(),
                                           [&](const std::string& e) { return e == t.elements[0]; });
            if (oneEl)
                o << ",\n     \"element\": " << jsonString(t.elements[0]);
            else {
                o << ",\n     \"elements\": [";
                for (size_t i = 0; i < t.elements.size(); ++i)
                    o << (i ? "," : "") << (i % 24 == 0 ? "\n      " : "") << jsonString(t.elements[i]);
                o << "]";
            }
        }
        o << "}" << (ti + 1 < s.templates.size() ? "," : "") << "\n";
    }
    o << "  ],\n  \"instances\": [\n";
    std::vector<std::string> paths(s.nodes.size());
    for (size_t i = 0; i < s.nodes.size(); ++i)
        paths[i] = jsonString(s.path(int(i)));
    for (size_t i = 0; i < s.instances.size(); ++i) {
        const Instance& inst = s.instances[i];
        const auto& q = inst.rotation;
        o << "    {\"template\": " << names.at(inst.templateIndex)
          << ", \"compartment\": " << paths.at(inst.node) << ", \"position\": [" << num(inst.position.x)
          << ", " << num(inst.position.y) << ", " << num(inst.position.z) << "], \"rotation\": [" << num(q.w)
          << ", " << num(q.x) << ", " << num(q.y) << ", " << num(q.z) << "]";
        if (inst.color != 0) o << ", \"color\": " << hexColor(inst.color);
        o << "}" << (i + 1 < s.instances.size() ? "," : "") << "\n";
    }
    o << "  ]\n}\n";
    return o.str();
}

void writeSceneFile(const std::filesystem::path& path, const Scene& scene) {
    io::writeFileAtomically(path, sceneToJson(scene));
}

} // namespace semshade
