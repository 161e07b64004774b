// semshade info: what a scene holds, per hierarchy node; semshade export-scene: any loaded
// scene as an editable scene file.
//
// `info --json` prints one object with stable keys, in this order:
//   scene, load_seconds, warnings [text] (a partial recipe), compartments, templates, instances,
//   atoms, host_bytes,
//   bounds {min [x,y,z], max [x,y,z], centre [x,y,z], radius}   (Å),
//   nodes [ {path, name, depth, parent (path or null), color "#rrggbb",
//            templates, instances, atoms            (molecules held by this node itself),
//            subtree {templates, instances, atoms}} (this node and all below it) ],
//   levels {framing_distance (Å, the default 1280x720 view), at_framing {k, k_plus_1, t},
//           list [ {level, name, regions, used, threshold (Å, null where unused),
//                   from, to (Å: the band where it takes part; from null = no limit)} ]}
// `templates` counts distinct templates used. Counts are integers; lengths in Å.
#include "CliProgress.hpp"
#include "CliUtil.hpp"
#include "Commands.hpp"
#include "io/AtomicFile.hpp"
#include "render/Camera.hpp"
#include "scene/RegionLevels.hpp"
#include "scene/SceneFile.hpp"
#include "scene/SceneSource.hpp"

#include <chrono>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace semshade::cli {
namespace {

struct NodeCounts {
    std::set<uint32_t> templates;
    uint64_t instances = 0, atoms = 0;
};

std::string thousands(uint64_t v) {
    std::string s = std::to_string(v);
    for (int i = int(s.size()) - 3; i > 0; i -= 3)
        s.insert(size_t(i), ",");
    return s;
}

std::string hex(PackedColor c) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c & 0xff, (c >> 8) & 0xff, (c >> 16) & 0xff);
    return buf;
}

struct LoadedScene {
    Scene scene;
    double seconds = 0.0;
};

LoadedScene load(const std::string& spec, const std::vector<StructureSelection>& selections) {
    const auto t0 = std::chrono::steady_clock::now();
    LoadedScene l{loadSceneReporting(spec, selections), 0.0};
    l.scene.validate();
    l.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return l;
}

/// One semantic level as `info` shows it: where the derived thresholds use it.
struct LevelRow {
    int level = 0;
    std::string name;
    uint64_t regions = 0;
    int used = -1;                                ///< position in RegionLevels::levels(), -1: left out
    double threshold = 0.0, from = 0.0, to = 0.0; ///< from < 0: no upper limit
};

std::vector<LevelRow> levelRows(const RegionLevels& lv) {
    std::vector<LevelRow> rows;
    const auto& used = lv.levels();
    const auto& th = lv.thresholds();
    for (int l = 0; l < lv.levelCount(); ++l) {
        LevelRow r{l, lv.levelName(l), lv.regionCount(l), -1, 0.0, 0.0, 0.0};
        for (size_t i = 0; i < used.size(); ++i)
            if (used[i] == l) {
                r.used = int(i);
                r.threshold = th[i];
                r.from = i == 0 ? -1.0 : double(th[i - 1]);
                r.to = i + 1 == used.size() ? 0.0 : double(th[i + 1]);
            }
        rows.push_back(r);
    }
    return rows;
}

void printLevels(const RegionLevels& lv, double framing) {
    const LevelSelection at = lv.select(framing);
    std::printf("\nsemantic levels (derived thresholds; the default view frames at %.1f Å: %s", framing,
                lv.levelName(at.levelK).c_str());
    if (at.twoLevels()) std::printf(" -> %s, t %.2f", lv.levelName(at.levelK1).c_str(), double(at.t));
    std::printf(")\n%-6s %-22s %11s   %s\n", "level", "name", "regions", "distance band (Å)");
    for (const LevelRow& r : levelRows(lv)) {
        std::printf("%-6d %-22s %11s   ", r.level, r.name.c_str(), thousands(r.regions).c_str());
        if (r.used < 0)
            std::printf("left out (%s)\n",
                        r.regions > 1 ? "not in levels.list" : "one region occludes nothing");
        else if (r.from < 0)
            std::printf("inf to %.1f, alone above %.1f\n", r.to, r.threshold);
        else
            std::printf("%.1f to %.1f, alone at %.1f\n", r.from, r.to, r.threshold);
    }
}

nlohmann::ordered_json levelsJson(const RegionLevels& lv, double framing) {
    const LevelSelection at = lv.select(framing);
    nlohmann::ordered_json j;
    j["framing_distance"] = framing;
    j["at_framing"] = {{"k", lv.levelName(at.levelK)}, {"k_plus_1", lv.levelName(at.levelK1)}, {"t", at.t}};
    auto list = nlohmann::ordered_json::array();
    for (const LevelRow& r : levelRows(lv)) {
        nlohmann::ordered_json e;
        e["level"] = r.level;
        e["name"] = r.name;
        e["regions"] = r.regions;
        e["used"] = r.used >= 0;
        const auto num = [&](double v) {
            return r.used < 0 || v < 0 ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(v);
        };
        e["threshold"] = num(r.threshold);
        e["from"] = num(r.from);
        e["to"] = num(r.to);
        list.push_back(e);
    }
    j["list"] = list;
    return j;
}

int runInfo(const std::string& spec, const std::vector<StructureSelection>& selections, bool asJson) {
    const LoadedScene loaded = load(spec, selections);
    const Scene& s = loaded.scene;
    const size_t n = s.nodes.size();
    std::vector<NodeCounts> own(n), sub(n);
    for (const auto& inst : s.instances) {
        const uint64_t atoms = s.templates[inst.templateIndex].atoms.size();
        NodeCounts& o = own[inst.node];
        o.templates.insert(inst.templateIndex);
        o.instances++;
        o.atoms += atoms;
        for (int a = int(inst.node); a >= 0; a = s.nodes[size_t(a)].parent) {
            sub[size_t(a)].templates.insert(inst.templateIndex);
            sub[size_t(a)].instances++;
            sub[size_t(a)].atoms += atoms;
        }
    }
    // Depth-first order, children under their parent.
    std::vector<int> order;
    std::vector<int> stack;
    for (int i = int(n) - 1; i >= 0; --i)
        if (s.nodes[size_t(i)].parent < 0) stack.push_back(i);
    while (!stack.empty()) {
        const int i = stack.back();
        stack.pop_back();
        order.push_back(i);
        const auto& ch = s.nodes[size_t(i)].children;
        for (auto it = ch.rbegin(); it != ch.rend(); ++it)
            stack.push_back(*it);
    }
    const Bounds& b = s.bounds();
    const glm::dvec3 c = s.centre();
    const RegionLevels levels(s, Settings{});
    const double framing = framingDistance(s, CameraSpec{}, 1280.0 / 720.0);

    if (asJson) {
        nlohmann::ordered_json j;
        j["scene"] = s.name;
        j["load_seconds"] = loaded.seconds;
        j["warnings"] = s.warnings;
        j["compartments"] = n;
        j["templates"] = s.templates.size();
        j["instances"] = s.instances.size();
        j["atoms"] = s.atomCount();
        j["host_bytes"] = s.hostBytes();
        j["bounds"] = {{"min", {b.min.x, b.min.y, b.min.z}},
                       {"max", {b.max.x, b.max.y, b.max.z}},
                       {"centre", {c.x, c.y, c.z}},
                       {"radius", b.radius()}};
        auto nodes = nlohmann::ordered_json::array();
        for (const int i : order) {
            const auto& node = s.nodes[size_t(i)];
            nlohmann::ordered_json e;
            e["path"] = s.path(i);
            e["name"] = node.name;
            e["depth"] = node.depth;
            e["parent"] = node.parent < 0 ? nlohmann::ordered_json(nullptr)
                                          : nlohmann::ordered_json(s.path(node.parent));
            e["color"] = hex(node.color);
            e["templates"] = own[size_t(i)].templates.size();
            e["instances"] = own[size_t(i)].instances;
            e["atoms"] = own[size_t(i)].atoms;
            e["subtree"] = {{"templates", sub[size_t(i)].templates.size()},
                            {"instances", sub[size_t(i)].instances},
                            {"atoms", sub[size_t(i)].atoms}};
            nodes.push_back(e);
        }
        j["nodes"] = nodes;
        j["levels"] = levelsJson(levels, framing);
        std::printf("%s\n", j.dump(2).c_str());
        return 0;
    }

    std::printf("scene         %s (loaded in %.2f s)\n", s.name.c_str(), loaded.seconds);
    std::printf("counts        %zu compartments, %zu templates, %s instances, %s atoms\n", n,
                s.templates.size(), thousands(s.instances.size()).c_str(), thousands(s.atomCount()).c_str());
    std::printf("bounds        min (%.1f, %.1f, %.1f)  max (%.1f, %.1f, %.1f) Å\n", b.min.x, b.min.y, b.min.z,
                b.max.x, b.max.y, b.max.z);
    std::printf("centre        (%.1f, %.1f, %.1f) Å, bounding radius %.1f Å\n", c.x, c.y, c.z, b.radius());
    std::printf("host memory   %.1f MB (templates + instances)\n\n", double(s.hostBytes()) / 1e6);
    std::printf("%-28s %9s %11s %13s   %11s %13s\n", "compartment", "templates", "instances", "atoms",
                "+below inst", "+below atoms");
    for (const int i : order) {
        const auto& node = s.nodes[size_t(i)];
        const std::string label = std::string(size_t(2 * node.depth), ' ') + node.name;
        std::printf("%-28s %9zu %11s %13s   %11s %13s\n", label.c_str(), own[size_t(i)].templates.size(),
                    thousands(own[size_t(i)].instances).c_str(), thousands(own[size_t(i)].atoms).c_str(),
                    thousands(sub[size_t(i)].instances).c_str(), thousands(sub[size_t(i)].atoms).c_str());
    }
    printLevels(levels, framing);
    return 0;
}

int runExport(const std::string& spec, const std::vector<StructureSelection>& selections,
              const std::string& out) {
    if (!isSceneFilePath(out)) throw UsageError("--out " + out + ": a scene file must end in .json");
    io::checkWritableTarget(out);
    const LoadedScene loaded = load(spec, selections);
    writeSceneFile(out, loaded.scene);
    std::printf("wrote %s (%zu compartments, %zu templates, %zu instances, %llu atoms)\n", out.c_str(),
                loaded.scene.nodes.size(), loaded.scene.templates.size(), loaded.scene.instances.size(),
                static_cast<unsigned long long>(loaded.scene.atomCount()));
    return 0;
}

} // namespace

Action addInfoCommand(CLI::App& app) {
    auto scene = std::make_shared<std::string>("builtin:hiv");
    auto json = std::make_shared<bool>(false);
    CLI::App* cmd =
        app.add_subcommand("info", "Validate a scene and print its hierarchy with counts per node");
    cmd->add_option("--scene", *scene, kSceneSpecHelp)->capture_default_str();
    cmd->add_flag("--json", *json, "Print JSON (stable keys, documented in app/cli/InfoCommand.cpp)");
    auto structure = std::make_shared<StructureFlags>();
    addStructureOptions(*cmd, *structure);
    addQuietOption(*cmd);
    return [scene, json, structure] {
        return runInfo(withStructureFlags(*scene, *structure), structure->selections(), *json);
    };
}

Action addExportSceneCommand(CLI::App& app) {
    auto scene = std::make_shared<std::string>("builtin:hiv");
    auto out = std::make_shared<std::string>();
    CLI::App* cmd = app.add_subcommand("export-scene",
                                       "Write any scene (builtin:hiv included) as an editable scene file");
    cmd->add_option("--scene", *scene, kSceneSpecHelp)->capture_default_str();
    cmd->add_option("--out", *out, "Scene file to write (.json); written atomically")->required();
    auto structure = std::make_shared<StructureFlags>();
    addStructureOptions(*cmd, *structure);
    addQuietOption(*cmd);
    return [scene, out, structure] {
        return runExport(withStructureFlags(*scene, *structure), structure->selections(), *out);
    };
}

} // namespace semshade::cli
