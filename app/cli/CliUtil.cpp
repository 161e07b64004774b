// Helpers shared by the CLI subcommands (CliUtil.hpp): device, structure and generated shading flags.
#include "CliUtil.hpp"

#include "io/DidYouMean.hpp"
#include "io/InputFile.hpp"
#include "preset/ParameterTable.hpp"
#include "preset/Preset.hpp"
#include "preset/PresetLibrary.hpp"
#include "scene/SceneSource.hpp"
#include "scene/StructureImport.hpp"

#include <charconv>
#include <stdexcept>
#include <sys/resource.h>

namespace semshade::cli {

std::string usageMessage(const CLI::App& cmd, const CLI::ParseError& error) {
    // CLI11 leaves what it could not place in the remaining() of the subcommand it was in.
    std::vector<std::string> extras = cmd.remaining();
    for (const CLI::App* p = cmd.get_parent(); extras.empty() && p; p = p->get_parent()) extras = p->remaining();
    // CLI11's messages and the words quoted here hold what the user typed: escaped and cut, so
    // the error stays one line (fuzz_cli found a control character echoed raw).
    if (extras.empty()) return io::quoteForMessage(error.what(), 300);
    const std::string& first = extras.front();
    std::vector<std::string> names;
    std::string listed;
    if (first.rfind('-', 0) == 0) {
        const std::string flag = first.substr(0, first.find('='));
        for (const CLI::Option* o : cmd.get_options()) {
            for (const auto& n : o->get_lnames()) names.push_back("--" + n);
            for (const auto& n : o->get_snames()) names.push_back("-" + n);
        }
        const std::string near = io::closestName(flag, names);
        return "unknown option '" + io::quoteForMessage(flag) + "'" + (near.empty() ? "" : " (did you mean " + near + "?)");
    }
    for (const CLI::App* sub : cmd.get_subcommands({})) {
        names.push_back(sub->get_name());
        listed += (listed.empty() ? "" : ", ") + sub->get_name();
    }
    if (names.empty()) return "unexpected argument '" + io::quoteForMessage(first) + "'";
    const std::string near = io::closestName(first, names);
    return "unknown command '" + io::quoteForMessage(first) + "'" + (near.empty() ? "" : " (did you mean " + near + "?)") +
           " (commands: " + listed + ")";
}

void nameTextTypes(CLI::App& app) {
    static const std::map<std::string, std::string> kinds = {
        {"--scene", "SPEC"},          {"--out", "FILE"},         {"--stats", "FILE"},
        {"--map", "FILE"},            {"--reference-cache", "FILE"}, {"--device", "INDEX|NAME"},
        {"--view-dir", "x,y,z"},      {"--up", "x,y,z"},         {"--aov", "NAME,..."},
        {"--bookmark", "NAME"},       {"--atoms", "N,..."},      {"--sizes", "WxH,..."},
        {"--views", "NAME,..."},      {"--quality", "{low|medium|high|ultra}"},
        {"images", "IMAGE ..."},      {"presets", "NAME|FILE ..."}};
    for (CLI::Option* o : app.get_options()) {
        if (o->get_type_name() != "TEXT") continue;
        const auto it = kinds.find(o->get_name());
        if (it != kinds.end()) o->type_name(it->second);
    }
    for (CLI::App* sub : app.get_subcommands({})) nameTextTypes(*sub);
}

glm::dvec3 parseVec3(const std::string& flag, const std::string& text) {
    glm::dvec3 v(0.0);
    size_t start = 0;
    for (int i = 0; i < 3; ++i) {
        const size_t comma = text.find(',', start);
        if ((i < 2) != (comma != std::string::npos))
            throw UsageError(flag + " '" + text +
                                        "': expected three comma-separated numbers x,y,z");
        const std::string part = text.substr(start, i < 2 ? comma - start : std::string::npos);
        double value = 0.0;
        const auto [ptr, ec] = std::from_chars(part.data(), part.data() + part.size(), value);
        if (part.empty() || ec != std::errc() || ptr != part.data() + part.size() || !std::isfinite(value))
            throw UsageError(flag + " '" + text + "': '" + part + "' is not a finite number");
        v[i] = value;
        start = comma + 1;
    }
    return v;
}

void addDeviceOption(CLI::App& cmd, std::string& spec) {
    cmd.add_option("--device", spec,
                   "OpenCL device: index or name substring from 'semshade devices' (default: first GPU, "
                   "else first CPU)");
}

void addStructureOptions(CLI::App& cmd, StructureFlags& f) {
    using Kind = SceneRequest::Kind;
    f.modelOpt = cmd.add_option("--model", f.model,
                                "Structure files: " + std::string(sceneParamHelp(Kind::Structure, "model")) +
                                    ", as SCENE?model=N");
    f.assemblyOpt = cmd.add_option("--assembly", f.assembly,
                                   "Structure files: " + std::string(sceneParamHelp(Kind::Structure, "assembly")) +
                                       ", as SCENE?assembly=N");
}

std::string withStructureFlags(const std::string& scene, const StructureFlags& f) {
    const bool model = f.modelOpt && f.modelOpt->count(), assembly = f.assemblyOpt && f.assemblyOpt->count();
    if (!model && !assembly) return scene;
    const char* flag = model ? "--model" : "--assembly";
    const SceneSpec spec = parseSceneSpec(scene);
    if (!isStructureFilePath(spec.name))
        throw UsageError(std::string(flag) +
                                    ": only structure files (.pdb, .ent, .cif, .mmcif, optionally "
                                    ".gz) have models and assemblies, not scene " +
                                    spec.name);
    std::string out = scene;
    const auto add = [&](const char* name, const std::string& key, int value, int lo) {
        if (value < lo || value > 1'000'000)
            throw UsageError(std::string(name) + " " + std::to_string(value) + ": outside [" +
                                        std::to_string(lo) + ", 1000000]");
        const auto it = spec.params.find(key);
        if (it != spec.params.end() && it->second != std::to_string(value))
            throw UsageError(std::string(name) + " " + std::to_string(value) + " disagrees with " +
                                        key + "=" + it->second + " in --scene " + scene);
        if (it == spec.params.end())
            out += (out.find('?') == std::string::npos ? "?" : "&") + key + "=" + std::to_string(value);
    };
    if (model) add("--model", "model", f.model, 1);
    if (assembly) add("--assembly", "assembly", f.assembly, 0);
    return out;
}

std::filesystem::path resolvePresetPath(const std::string& arg) {
    try {
        return resolvePreset(arg);
    } catch (const std::invalid_argument& e) {
        throw UsageError("--preset " + arg + ": " + e.what());
    }
}

void addSettingsOptions(CLI::App& cmd, SettingsFlags& flags) {
    cmd.add_option("--preset", flags.preset,
                   "Preset JSON file, or the name of a user or shipped preset (see 'semshade preset list')")
        ->type_name("NAME|FILE");
    cmd.add_option("--quality", flags.quality, "Sample counts, march steps and blur radii")
        ->type_name("{low|medium|high|ultra}")
        ->check(CLI::IsMember(enumNameStrings<Quality>()));
    // One flag per parameter of the table; applied last, validated by the table.
    for (const auto& def : parameterTable()) {
        const std::string name(def.name);
        std::string names;
        for (const auto& n : def.flagNames()) names += (names.empty() ? "" : ",") + n;
        std::string help(def.description);
        if (!def.unit.empty()) help += " (" + std::string(def.unit) + ")";
        if (def.kind == ParamKind::Color) help += "; #rrggbb is sRGB";
        cmd.add_option_function<std::string>(
               names, [&flags, name](const std::string& v) { flags.params[name] = v; }, help)
            ->type_name(def.typeName())
            ->group("Shading parameters");
    }
}

Settings settingsFrom(const SettingsFlags& flags) {
    Settings s;
    if (!flags.preset.empty()) s = loadPreset(resolvePresetPath(flags.preset));
    if (!flags.quality.empty()) applyQuality(s, parseQuality(flags.quality));
    for (const auto& [name, text] : flags.params) {
        const ParamDef* def = findParameter(name);
        try {
            def->set(s, text);
        } catch (const std::invalid_argument& e) {
            throw UsageError(def->flag() + " " + text + ": " +
                                        std::string(e.what()).substr(name.size() + 2));
        }
    }
    return s;
}

size_t peakHostBytes() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return size_t(usage.ru_maxrss) * 1024;
}

void refuseCollidingOutputs(const std::vector<io::NamedOutput>& outputs,
                            const std::vector<io::NamedOutput>& inputs) {
    if (const std::string collision = io::collidingOutputs(outputs, inputs); !collision.empty())
        throw UsageError(collision);
}

} // namespace semshade::cli
