// Preset JSON reading and writing against the parameter table (Preset.hpp).
#include "preset/Preset.hpp"

#include "io/AtomicFile.hpp"
#include "io/InputFile.hpp"
#include "io/OneLine.hpp"
#include "io/Srgb.hpp"
#include "preset/ParameterTable.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

namespace semshade {
namespace {

using Json = nlohmann::ordered_json;

// "occlusion.near_radius" → {"occlusion", "near_radius"}.
std::vector<std::string> splitPath(std::string_view name) {
    std::vector<std::string> parts;
    size_t start = 0;
    while (true) {
        const size_t dot = name.find('.', start);
        parts.emplace_back(
            name.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start));
        if (dot == std::string_view::npos) return parts;
        start = dot + 1;
    }
}

std::string jsonPointer(const std::vector<std::string>& parts) {
    std::string p;
    for (const auto& s : parts)
        p += "/" + s;
    return p;
}

// The value's text in the form ParamDef::set() parses.
std::string valueText(const ParamDef& def, const Json& v, const std::string& where) {
    const auto fail = [&](const std::string& expected) -> std::string {
        throw std::invalid_argument(where + ": expected " + expected + ", got " +
                                    io::quoteForMessage(v.dump()));
    };
    const auto number = [&](const Json& x) -> std::string {
        if (!x.is_number()) fail("a number in " + def.rangeText());
        std::ostringstream os;
        os.precision(9);
        os << x.get<double>();
        return os.str();
    };
    switch (def.kind) {
    case ParamKind::Float:
    case ParamKind::Int:
        return number(v);
    case ParamKind::Bool:
        if (!v.is_boolean()) fail("true or false");
        return v.get<bool>() ? "true" : "false";
    case ParamKind::Enum:
        if (!v.is_string()) fail("one of " + def.rangeText());
        return v.get<std::string>();
    case ParamKind::Color:
    case ParamKind::Direction:
        if (!v.is_array() || v.size() != 3) fail("an array of 3 numbers");
        return number(v[0]) + "," + number(v[1]) + "," + number(v[2]);
    case ParamKind::FloatList:
    case ParamKind::IntList: {
        if (!v.is_array()) fail("an array of numbers");
        std::string out;
        for (const auto& x : v)
            out += (out.empty() ? "" : ",") + number(x);
        return out;
    }
    }
    return {};
}

Json valueJson(const ParamDef& def, const Settings& s) {
    const std::string text = def.get(s);
    switch (def.kind) {
    case ParamKind::Float:
        return std::stod(text);
    case ParamKind::Int:
        return std::stoi(text);
    case ParamKind::Bool:
        return text == "true";
    case ParamKind::Enum:
        return text;
    default: {
        Json arr = Json::array();
        std::stringstream ss(text);
        for (std::string part; std::getline(ss, part, ',');) {
            if (def.kind == ParamKind::IntList)
                arr.push_back(std::stoi(part));
            else
                arr.push_back(std::stod(part));
        }
        return arr;
    }
    }
}

// "#rrggbb" (sRGB codes) as the linear RGB the settings hold; nullopt if it is not that.
std::optional<Rgb> hexToLinear(const std::string& text) {
    if (text.size() != 7 || text[0] != '#') return std::nullopt;
    Rgb out{};
    for (int c = 0; c < 3; ++c) {
        int v = 0;
        for (int k = 0; k < 2; ++k) {
            const char ch = text[size_t(1 + 2 * c + k)];
            const int d = ch >= '0' && ch <= '9'   ? ch - '0'
                          : ch >= 'a' && ch <= 'f' ? ch - 'a' + 10
                          : ch >= 'A' && ch <= 'F' ? ch - 'A' + 10
                                                   : -1;
            if (d < 0) return std::nullopt;
            v = v * 16 + d;
        }
        out[size_t(c)] = float(io::srgbToLinear(v / 255.0));
    }
    return out;
}

std::string linearToHex(const Rgb& c) {
    char buf[8];
    const auto code = [](float v) { return int(std::lround(io::linearToSrgb(double(v)) * 255.0)); };
    std::snprintf(buf, sizeof buf, "#%02x%02x%02x", code(c[0]), code(c[1]), code(c[2]));
    return buf;
}

void parseRegions(const nlohmann::json& regions, const std::string& where, Settings& s) {
    if (!regions.is_object())
        throw std::invalid_argument(where + "/regions: expected an object keyed by hierarchy path");
    s.regionFlags.clear();
    s.regionColors.clear();
    for (const auto& [path, flags] : regions.items()) {
        const std::string at = where + "/regions/" + io::quoteForMessage(path);
        if (!flags.is_object()) throw std::invalid_argument(at + ": expected an object of flags");
        RegionFlagOverrides o;
        bool anyFlag = false;
        for (const auto& [key, value] : flags.items()) {
            if (key == "color") {
                const std::optional<Rgb> c =
                    value.is_string() ? hexToLinear(value.get<std::string>()) : std::nullopt;
                if (!c) throw std::invalid_argument(at + "/color: expected \"#rrggbb\"");
                s.regionColors[path] = *c;
                continue;
            }
            anyFlag = true;
            const std::optional<RegionFlag> flag = regionFlagFromKey(key);
            if (!flag)
                throw std::invalid_argument(at + "/" + key + ": unknown flag (known: " + regionFlagKeyList() +
                                            ", color)");
            if (!value.is_boolean()) throw std::invalid_argument(at + "/" + key + ": expected true or false");
            o.*regionFlagInfo(*flag).field = value.get<bool>();
        }
        // A colour-only entry sets no flags: it leaves no flag entry behind either.
        if (anyFlag || !s.regionColors.count(path)) s.regionFlags[path] = o;
    }
}

// {"selections": {"SEL": {"visible": false}, ...}}: gemmi selections of structure files, in order.
void parseSelections(const Json& selections, const std::string& source, Settings& s) {
    const std::string where = source + ": /selections";
    if (!selections.is_object())
        throw std::invalid_argument(where + ": expected an object keyed by gemmi selection");
    s.selections.clear();
    for (const auto& [text, rule] : selections.items()) {
        const std::string at = where + "/" + io::quoteForMessage(text);
        if (!rule.is_object()) throw std::invalid_argument(at + ": expected an object (keys: visible)");
        StructureSelection sel{text, std::nullopt, "preset " + source + " /selections"};
        for (const auto& [key, value] : rule.items()) {
            if (key != "visible")
                throw std::invalid_argument(at + "/" + key + ": unknown key (known: visible)");
            if (!value.is_boolean()) throw std::invalid_argument(at + "/" + key + ": expected true or false");
            sel.visible = value.get<bool>();
        }
        checkSelectionSyntax(sel);
        s.selections.push_back(sel);
    }
}

// {"bookmarks": [{"name": "...", "distance": Å, "view_dir": [x,y,z], "up": [x,y,z]}, ...]}
void parseCamera(const Json& camera, const std::string& source, Settings& s) {
    const std::string where = source + ": /camera";
    if (!camera.is_object()) throw std::invalid_argument(where + ": expected an object");
    for (const auto& [key, value] : camera.items())
        if (key != "bookmarks")
            throw std::invalid_argument(where + "/" + key + ": unknown key (known: bookmarks)");
    if (!camera.contains("bookmarks")) return;
    const Json& list = camera["bookmarks"];
    if (!list.is_array()) throw std::invalid_argument(where + "/bookmarks: expected an array");
    s.bookmarks.clear();
    for (size_t i = 0; i < list.size(); ++i) {
        const std::string at = where + "/bookmarks/" + std::to_string(i);
        const Json& b = list[i];
        if (!b.is_object()) throw std::invalid_argument(at + ": expected an object");
        CameraBookmark bm;
        const auto vec = [&](const char* key, Vec3f& out) {
            if (!b.contains(key)) return;
            const Json& v = b[key];
            if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
                throw std::invalid_argument(at + "/" + key + ": expected an array of 3 numbers");
            for (int c = 0; c < 3; ++c) {
                // Range-checked in double: a float conversion of 1e300 is undefined behaviour.
                const double x = v[c].get<double>();
                if (!(std::abs(x) <= 1e30))
                    throw std::invalid_argument(at + "/" + key + ": components must be finite, |x| <= 1e30");
                out[c] = float(x);
            }
            if (out[0] == 0.0f && out[1] == 0.0f && out[2] == 0.0f)
                throw std::invalid_argument(at + "/" + key + ": must not be the zero vector");
        };
        for (const auto& [key, value] : b.items())
            if (key != "name" && key != "distance" && key != "view_dir" && key != "up")
                throw std::invalid_argument(at + "/" + key +
                                            ": unknown key (known: name, distance, view_dir, up)");
        if (!b.contains("name") || !b["name"].is_string() || b["name"].get<std::string>().empty())
            throw std::invalid_argument(at + "/name: expected a non-empty string");
        bm.name = b["name"].get<std::string>();
        if (!b.contains("distance") || !b["distance"].is_number() || !(b["distance"].get<double>() > 0.0) ||
            !std::isfinite(b["distance"].get<double>()))
            throw std::invalid_argument(at + "/distance: expected a positive number of Å");
        bm.distance = b["distance"].get<double>();
        vec("view_dir", bm.viewDir);
        vec("up", bm.up);
        // The same test as makeCamera's, so that `preset check` refuses what `render` would.
        if (upViewSine(bm.viewDir, bm.up) < kMinUpViewSine)
            throw std::invalid_argument(
                at + "/up: parallel to view_dir (a camera needs an up direction off its view)");
        s.bookmarks.push_back(bm);
    }
}

// Walks the object; every leaf must be a table parameter (or the region map / version).
void parseObject(const Json& obj, std::vector<std::string>& path, const std::string& source, Settings& s) {
    for (const auto& [key, value] : obj.items()) {
        path.push_back(key);
        const std::string name = [&] {
            std::string n;
            for (const auto& p : path)
                n += (n.empty() ? "" : ".") + p;
            return n;
        }();
        const std::string where = source + ": " + jsonPointer(path);
        if (const ParamDef* def = findParameter(name)) {
            try {
                def->set(s, valueText(*def, value, where));
            } catch (const std::invalid_argument& e) {
                const std::string msg = e.what();
                throw std::invalid_argument(
                    msg.rfind(where, 0) == 0 ? msg : where + ": " + msg.substr(msg.find(':') + 2));
            }
        } else if (value.is_object() && !findParameter(name)) {
            bool prefix = false;
            for (const auto& p : parameterTable())
                prefix = prefix || p.name.rfind(name + ".", 0) == 0;
            if (!prefix) {
                const std::string near = closestParameterName(name);
                throw std::invalid_argument(
                    where + ": unknown key" +
                    (near.empty() ? "" : " (did you mean " + jsonPointer(splitPath(near)) + "?)"));
            }
            parseObject(value, path, source, s);
        } else {
            const std::string near = closestParameterName(name);
            throw std::invalid_argument(
                where + ": unknown key" +
                (near.empty() ? "" : " (did you mean " + jsonPointer(splitPath(near)) + "?)"));
        }
        path.pop_back();
    }
}

} // namespace

/// parsePreset without the one-line guard.
static Settings parsePresetText(const std::string& text, const std::string& source, Settings s) {
    io::checkJsonDepth(text, source); // before anything recurses over the tree
    Json j;
    nlohmann::json regions; // sorted map: a region map of 300,000 paths parses in n log n
    bool hasRegions = false;
    try {
        // The document keeps its key order (ordered_json), but an ordered object inserts in
        // linear time, so "regions" is dropped from that parse and read by a second one.
        j = Json::parse(text, [&](int depth, Json::parse_event_t event, Json& parsed) {
            if (depth == 1 && event == Json::parse_event_t::key && parsed == "regions") {
                hasRegions = true;
                return false;
            }
            return true;
        });
        if (hasRegions) regions = nlohmann::json::parse(text)["regions"];
    } catch (const nlohmann::json::exception& e) { // syntax, and out_of_range for numbers like 1e999
        // nlohmann quotes the "last read" text, which may be a whole line: cut it (fuzz_preset).
        throw std::invalid_argument(source + ": invalid JSON: " + io::quoteForMessage(e.what(), 200));
    }
    if (!j.is_object()) throw std::invalid_argument(source + ": a preset must be a JSON object");
    if (!j.contains("version"))
        throw std::invalid_argument(source + ": /version: missing (this build writes " +
                                    std::to_string(kPresetVersion) + ")");
    if (!j["version"].is_number_integer() ||
        j["version"].get<int64_t>() != kPresetVersion) // int64: 2^32+1 is not 1
        throw std::invalid_argument(source + ": /version: " + io::quoteForMessage(j["version"].dump()) +
                                    " is not supported (expected " + std::to_string(kPresetVersion) + ")");
    Json rest = j;
    rest.erase("version");
    for (const char* key : {"name", "description"}) {
        if (!rest.contains(key)) continue;
        if (!rest[key].is_string()) throw std::invalid_argument(source + ": /" + key + ": expected a string");
        (std::string(key) == "name" ? s.presetName : s.presetDescription) = rest[key].get<std::string>();
        rest.erase(key);
    }
    if (rest.contains("camera")) {
        parseCamera(rest["camera"], source, s);
        rest.erase("camera");
    }
    if (hasRegions) parseRegions(regions, source + ": ", s);
    if (rest.contains("selections")) {
        parseSelections(rest["selections"], source, s);
        rest.erase("selections");
    }
    std::vector<std::string> path;
    parseObject(rest, path, source, s);
    return s;
}

Settings parsePreset(const std::string& text, const std::string& source, Settings s) {
    return io::oneLineErrors([&] { return parsePresetText(text, source, std::move(s)); });
}

Settings loadPreset(const std::filesystem::path& path, Settings base) {
    const std::string text =
        io::oneLineErrors([&] { return io::readInputFile(path, "preset", kMaxPresetBytes); });
    return parsePreset(text, path.string(), std::move(base));
}

std::string presetToJson(const Settings& s) {
    Json j;
    j["version"] = kPresetVersion;
    if (!s.presetName.empty()) j["name"] = s.presetName;
    if (!s.presetDescription.empty()) j["description"] = s.presetDescription;
    for (const auto& def : parameterTable()) {
        Json* node = &j;
        const auto parts = splitPath(def.name);
        for (size_t i = 0; i + 1 < parts.size(); ++i)
            node = &(*node)[parts[i]];
        (*node)[parts.back()] = valueJson(def, s);
    }
    Json regions = Json::object();
    // ordered_map's operator[] searches linearly; the keys of a std::map are unique and sorted,
    // so they go straight onto the vector it is made of (linear, not quadratic, in the regions).
    auto& entries =
        static_cast<std::vector<std::pair<const std::string, Json>>&>(regions.get_ref<Json::object_t&>());
    std::set<std::string> paths; // flags and colours, each path once, sorted
    for (const auto& entry : s.regionFlags)
        paths.insert(entry.first);
    for (const auto& entry : s.regionColors)
        paths.insert(entry.first);
    entries.reserve(paths.size());
    for (const std::string& path : paths) {
        Json flags = Json::object();
        if (const auto it = s.regionFlags.find(path); it != s.regionFlags.end())
            for (const RegionFlagInfo& f : kRegionFlagInfo)
                if (it->second.*f.field) flags[std::string(f.key)] = *(it->second.*f.field);
        if (const auto it = s.regionColors.find(path); it != s.regionColors.end())
            flags["color"] = linearToHex(it->second);
        entries.emplace_back(path, std::move(flags));
    }
    j["regions"] = std::move(regions);
    if (!s.selections.empty()) { // written only when set: presets without any stay as they were
        Json selections = Json::object();
        for (const StructureSelection& sel : s.selections)
            selections[sel.text] = sel.visible ? Json{{"visible", *sel.visible}} : Json::object();
        j["selections"] = std::move(selections);
    }
    Json marks = Json::array();
    for (const auto& b : s.bookmarks)
        marks.push_back({{"name", b.name},
                         {"distance", b.distance},
                         {"view_dir", {b.viewDir[0], b.viewDir[1], b.viewDir[2]}},
                         {"up", {b.up[0], b.up[1], b.up[2]}}});
    j["camera"] = {{"bookmarks", marks}};
    return j.dump(2) + "\n";
}

void savePreset(const std::filesystem::path& path, const Settings& s) {
    io::checkWritableTarget(path);
    io::writeFileAtomically(path, presetToJson(s));
}

} // namespace semshade
