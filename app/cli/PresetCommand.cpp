// semshade preset list | check PRESET... | diff A B: list the user and shipped presets, validate
// presets against the parameter table, and show which parameters and region flags two presets
// set differently. PRESET is a file or a preset name, as for render --preset.
#include "CliUtil.hpp"
#include "Commands.hpp"
#include "io/OneLine.hpp"
#include "preset/ParameterTable.hpp"
#include "preset/Preset.hpp"
#include "preset/PresetLibrary.hpp"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <set>

namespace semshade::cli {
namespace {

// A name that is no preset: usage, as for --preset.
std::filesystem::path resolvePresetArg(const std::string& arg) {
    return resolvePresetPath(arg, "");
}

std::string flagText(const std::optional<bool>& v) {
    return v ? (*v ? "true" : "false") : "inherit";
}

int runList() {
    const auto entries = listPresets();
    size_t width = 4;
    for (const auto& e : entries)
        width = std::max(width, e.name.size());
    for (const auto& e : entries) {
        std::string description;
        try {
            const Settings s = loadPreset(e.path);
            description = s.presetDescription.empty() ? s.presetName : s.presetDescription;
        } catch (const std::exception& error) {
            description = std::string("(invalid: ") + error.what() + ")";
        }
        std::printf("%-*s  %-7s  %s%s\n", int(width), io::oneLine(e.name).c_str(),
                    e.origin == PresetOrigin::User ? "user" : "shipped", io::oneLine(description).c_str(),
                    e.shadowed ? " (hidden by the user preset of the same name)" : "");
    }
    std::printf("user presets: %s\nshipped presets: %s\n", userPresetDir().c_str(),
                shippedPresetDir().c_str());
    return 0;
}

int runDiff(const std::string& a, const std::string& b) {
    const Settings sa = loadPreset(resolvePresetArg(a)), sb = loadPreset(resolvePresetArg(b));
    int differences = 0;
    for (const auto& def : parameterTable()) {
        const std::string va = def.get(sa), vb = def.get(sb);
        if (va == vb) continue;
        std::printf("%-28s %s  →  %s\n", std::string(def.name).c_str(), va.c_str(), vb.c_str());
        ++differences;
    }
    std::set<std::string> paths;
    for (const auto& [p, f] : sa.regionFlags)
        paths.insert(p);
    for (const auto& [p, f] : sb.regionFlags)
        paths.insert(p);
    for (const auto& p : paths) {
        const RegionFlagOverrides none;
        const auto ia = sa.regionFlags.find(p), ib = sb.regionFlags.find(p);
        const RegionFlagOverrides& fa = ia == sa.regionFlags.end() ? none : ia->second;
        const RegionFlagOverrides& fb = ib == sb.regionFlags.end() ? none : ib->second;
        for (const RegionFlagInfo& f : kRegionFlagInfo)
            if (fa.*f.field != fb.*f.field) {
                std::printf("regions/%s/%s  %s  →  %s\n", p.c_str(), std::string(f.key).c_str(),
                            flagText(fa.*f.field).c_str(), flagText(fb.*f.field).c_str());
                ++differences;
            }
    }
    if (differences == 0) std::printf("no differences\n");
    return 0;
}

} // namespace

Action addPresetCommand(CLI::App& app) {
    CLI::App* cmd =
        app.add_subcommand("preset", "List presets, check them against the parameter table, or diff two");
    cmd->require_subcommand(1);
    auto files = std::make_shared<std::vector<std::string>>();
    auto pair = std::make_shared<std::vector<std::string>>();
    CLI::App* list =
        cmd->add_subcommand("list", "User and shipped presets, one line each with its description");
    CLI::App* check = cmd->add_subcommand("check", "Validate presets; the first error names the JSON path");
    check->add_option("presets", *files, "Preset files or names (see 'preset list')")->required();
    CLI::App* diff =
        cmd->add_subcommand("diff", "Parameters and region flags that differ between two presets");
    diff->add_option("presets", *pair, "Two preset files or names")->required()->expected(2);
    return [list, check, files, pair] {
        if (list->parsed()) return runList();
        if (check->parsed()) {
            for (const auto& f : *files) {
                const Settings s = loadPreset(resolvePresetArg(f)); // throws with file and JSON path
                const std::string name = s.presetName.empty() ? "" : ", \"" + s.presetName + "\"";
                std::printf("%s: ok (%s%s)\n", f.c_str(), toString(s.mode), name.c_str());
            }
            return 0;
        }
        return runDiff((*pair)[0], (*pair)[1]);
    };
}

} // namespace semshade::cli
