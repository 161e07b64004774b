// Helpers shared by the CLI subcommands (CliUtil.hpp): device, structure and generated shading flags.
#include "CliUtil.hpp"

#include "preset/ParameterTable.hpp"
#include "preset/Preset.hpp"
#include "scene/SceneSource.hpp"
#include "scene/StructureImport.hpp"

#include <charconv>
#include <stdexcept>
#include <sys/resource.h>

namespace semshade::cli {

glm::dvec3 parseVec3(const std::string& flag, const std::string& text) {
    glm::dvec3 v(0.0);
    size_t start = 0;
    for (int i = 0; i < 3; ++i) {
        const size_t comma = text.find(',', start);
        if ((i < 2) != (comma != std::string::npos))
            throw std::invalid_argument(flag + " '" + text +
                                        "': expected three comma-separated numbers x,y,z");
        const std::string part = text.substr(start, i < 2 ? comma - start : std::string::npos);
        double value = 0.0;
        const auto [ptr, ec] = std::from_chars(part.data(), part.data() + part.size(), value);
        if (part.empty() || ec != std::errc() || ptr != part.data() + part.size() || !std::isfinite(value))
            throw std::invalid_argument(flag + " '" + text + "': '" + part + "' is not a finite number");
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
    f.modelOpt = cmd.add_option("--model", f.model,
                                "Structure files: the N-th model (1-based; default 1), as SCENE?model=N");
    f.assemblyOpt = cmd.add_option("--assembly", f.assembly,
                                   "Structure files: expand biological assembly N (0: asymmetric unit, the "
                                   "default), as SCENE?assembly=N");
}

std::string withStructureFlags(const std::string& scene, const StructureFlags& f) {
    const bool model = f.modelOpt && f.modelOpt->count(), assembly = f.assemblyOpt && f.assemblyOpt->count();
    if (!model && !assembly) return scene;
    const char* flag = model ? "--model" : "--assembly";
    const SceneSpec spec = parseSceneSpec(scene);
    if (!isStructureFilePath(spec.name))
        throw std::invalid_argument(std::string(flag) +
                                    ": only structure files (.pdb, .ent, .cif, .mmcif, optionally "
                                    ".gz) have models and assemblies, not scene " +
                                    spec.name);
    std::string out = scene;
    const auto add = [&](const char* name, const std::string& key, int value, int lo) {
        if (value < lo || value > 1'000'000)
            throw std::invalid_argument(std::string(name) + " " + std::to_string(value) + ": outside [" +
                                        std::to_string(lo) + ", 1000000]");
        const auto it = spec.params.find(key);
        if (it != spec.params.end() && it->second != std::to_string(value))
            throw std::invalid_argument(std::string(name) + " " + std::to_string(value) + " disagrees with " +
                                        key + "=" + it->second + " in --scene " + scene);
        if (it == spec.params.end())
            out += (out.find('?') == std::string::npos ? "?" : "&") + key + "=" + std::to_string(value);
    };
    if (model) add("--model", "model", f.model, 1);
    if (assembly) add("--assembly", "assembly", f.assembly, 0);
    return out;
}

std::filesystem::path resolvePresetPath(const std::string& arg) {
    const std::filesystem::path p = arg;
    if (std::filesystem::exists(p)) return p;
    const std::filesystem::path shipped = std::filesystem::path(SEMSHADE_PRESET_DIR) / (arg + ".json");
    if (p.extension().empty() && std::filesystem::exists(shipped)) return shipped;
    throw std::invalid_argument("--preset " + arg +
                                ": no such file (shipped presets are in " SEMSHADE_PRESET_DIR ")");
}

void addSettingsOptions(CLI::App& cmd, SettingsFlags& flags) {
    cmd.add_option("--preset", flags.preset, "Preset JSON file, or the name of a shipped preset in presets/");
    cmd.add_option("--quality", flags.quality,
                   "Quality level: low|medium|high|ultra (sample counts, steps, blur)");
    cmd.add_option("--shading", flags.shading, "Shading mode: semantic|ssdo|ssao|flat");
    // One flag per parameter of the table; applied last, validated by the table.
    for (const auto& def : parameterTable()) {
        const std::string name(def.name);
        const std::string help = std::string(def.description) + " " + def.rangeText();
        cmd.add_option_function<std::string>(
               def.flag(), [&flags, name](const std::string& v) { flags.params[name] = v; }, help)
            ->group("Shading parameters");
    }
}

Settings settingsFrom(const SettingsFlags& flags) {
    Settings s;
    if (!flags.preset.empty()) s = loadPreset(resolvePresetPath(flags.preset));
    if (!flags.quality.empty()) applyQuality(s, parseQuality(flags.quality));
    if (!flags.shading.empty()) s.mode = parseShadingMode(flags.shading);
    for (const auto& [name, text] : flags.params) {
        const ParamDef* def = findParameter(name);
        try {
            def->set(s, text);
        } catch (const std::invalid_argument& e) {
            throw std::invalid_argument(def->flag() + " " + text + ": " +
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

} // namespace semshade::cli
