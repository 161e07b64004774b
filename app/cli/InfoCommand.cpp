// semshade info: what a scene holds, per hierarchy node; semshade export-scene: any loaded
// scene as an editable scene file.
//
// `info --json` prints one object with stable keys, in this order:
//   scene, load_seconds, warnings [text] (a partial recipe), compartments, templates, instances,
//   atoms, host_bytes,
//   bounds {min [x,y,z], max [x,y,z], centre [x,y,z], radius}   (Å),
//   nodes [ {path, name, depth, parent (path or null), color "#rrggbb",
//            templates, instances, atoms            (molecules held by this node itself),
//            subtree {templates, instances, atoms}} (this node and all below it) ]
// `templates` counts distinct templates used. Counts are integers; lengths in Å.
#include "CliProgress.hpp"
#include "CliUtil.hpp"
#include "Commands.hpp"
#include "io/AtomicFile.hpp"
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

LoadedScene load(const std::string& spec) {
    const auto t0 = std::chrono::steady_clock::now();
    LoadedScene l{loadSceneReporting(spec), 0.0};
    l.scene.validate();
    l.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return l;
}

int runInfo(const std::string& spec, bool asJson) {
    const LoadedScene loaded = load(spec);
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
    return 0;
}

int runExport(const std::string& spec, const std::string& out) {
    if (!isSceneFilePath(out)) throw UsageError("--out " + out + ": a scene file must end in .json");
    io::checkWritableTarget(out);
    const LoadedScene loaded = load(spec);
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
    return [scene, json, structure] { return runInfo(withStructureFlags(*scene, *structure), *json); };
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
    return [scene, out, structure] { return runExport(withStructureFlags(*scene, *structure), *out); };
}

} // namespace semshade::cli
