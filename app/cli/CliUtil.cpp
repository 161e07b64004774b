// Helpers shared by the CLI subcommands (CliUtil.hpp): device, structure and generated shading flags.
#include "CliUtil.hpp"

#include "io/DidYouMean.hpp"
#include "io/InputFile.hpp"
#include "preset/ParameterTable.hpp"
#include "preset/Preset.hpp"
#include "preset/PresetLibrary.hpp"
#include "scene/SceneSource.hpp"
#include "scene/StructureImport.hpp"
#include "workspace/FrameOutput.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>

namespace semshade::cli {

namespace {

// CLI11 reports a bad value as "--flag: what" (ValidationError, ArgumentMismatch,
// ConversionError): the value the user gave goes after the flag, "--size 96x: ...", so the
// line shows what was wrong even when CLI11's own part does not.
std::string withGivenValue(const CLI::App& cmd, const std::string& message) {
    const size_t colon = message.find(": ");
    if (colon == std::string::npos || message.rfind("-", 0) != 0) return message;
    const CLI::Option* opt = cmd.get_option_no_throw(message.substr(0, colon));
    if (!opt || opt->results().empty()) return message;
    return message.substr(0, colon) + " " + givenValue(*opt) + message.substr(colon);
}

} // namespace

std::string givenValue(const CLI::Option& opt) {
    const std::string delimiter(1, opt.get_delimiter() ? opt.get_delimiter() : ' ');
    std::string given;
    for (const std::string& r : opt.results())
        given += (given.empty() ? "" : delimiter) + r;
    return given;
}

std::string usageMessage(const CLI::App& cmd, const CLI::ParseError& error) {
    // CLI11 leaves what it could not place in the remaining() of the subcommand it was in.
    std::vector<std::string> extras = cmd.remaining();
    for (const CLI::App* p = cmd.get_parent(); extras.empty() && p; p = p->get_parent())
        extras = p->remaining();
    // CLI11's messages and the words quoted here hold what the user typed: escaped and cut, so
    // the error stays one line (fuzz_cli found a control character echoed raw).
    if (extras.empty()) return io::quoteForMessage(withGivenValue(cmd, error.what()), 300);
    const std::string& first = extras.front();
    std::vector<std::string> names;
    std::string listed;
    if (first.rfind('-', 0) == 0) {
        const std::string flag = first.substr(0, first.find('='));
        for (const CLI::Option* o : cmd.get_options()) {
            for (const auto& n : o->get_lnames())
                names.push_back("--" + n);
            for (const auto& n : o->get_snames())
                names.push_back("-" + n);
        }
        const std::string near = io::closestName(flag, names);
        return "unknown option '" + io::quoteForMessage(flag) + "'" +
               (near.empty() ? "" : " (did you mean " + near + "?)");
    }
    for (const CLI::App* sub : cmd.get_subcommands({})) {
        names.push_back(sub->get_name());
        listed += (listed.empty() ? "" : ", ") + sub->get_name();
    }
    if (names.empty()) return "unexpected argument '" + io::quoteForMessage(first) + "'";
    const std::string near = io::closestName(first, names);
    return "unknown command '" + io::quoteForMessage(first) + "'" +
           (near.empty() ? "" : " (did you mean " + near + "?)") + " (commands: " + listed + ")";
}

void nameTextTypes(CLI::App& app) {
    static const std::map<std::string, std::string> kinds = {
        {"--scene", "SPEC"},           {"--out", "FILE"},
        {"--stats", "FILE"},           {"--map", "FILE"},
        {"--reference-cache", "FILE"}, {"--device", "INDEX|NAME"},
        {"--bookmark", "NAME"},        {"--sizes", "WxH,..."},
        {"--views", "NAME,..."},       {"--quality", "{low|medium|high|ultra}"},
        {"images", "IMAGE ..."},       {"presets", "NAME|FILE ..."}};
    for (CLI::Option* o : app.get_options()) {
        if (o->get_type_name() != "TEXT") continue;
        const auto it = kinds.find(o->get_name());
        if (it != kinds.end()) o->type_name(it->second);
    }
    for (CLI::App* sub : app.get_subcommands({}))
        nameTextTypes(*sub);
}

namespace {

// A bound as written in messages and --help: "8192", "0.1", "1e-05".
std::string boundText(double v) {
    if (v == std::floor(v) && std::fabs(v) < 1e15) return std::to_string(static_cast<long long>(v));
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

std::string quotedItem(const std::string& item) {
    return "'" + io::quoteForMessage(item, 80) + "'";
}

// CLI11's own conversions, which the option's value goes through after the validators.
std::optional<double> numberOf(const std::string& text, bool integer) {
    if (integer) {
        long long n = 0;
        if (!CLI::detail::lexical_cast(text, n)) return std::nullopt;
        return double(n);
    }
    double v = 0.0;
    if (!CLI::detail::lexical_cast(text, v) || !std::isfinite(v)) return std::nullopt;
    return v;
}

} // namespace

CLI::Validator finiteNumber() {
    return CLI::Validator(
        [](std::string& item) {
            return numberOf(item, false) ? std::string() : quotedItem(item) + " is not a finite number";
        },
        "", "finite number");
}

CLI::Validator numberIn(double lo, double hi, bool integer) {
    const std::string range = "[" + boundText(lo) + ", " + boundText(hi) + "]";
    return CLI::Validator(
        [=](std::string& item) {
            const std::optional<double> v = numberOf(item, integer);
            if (!v)
                return quotedItem(item) + (integer ? " is not a whole number" : " is not a finite number");
            if (*v < lo || *v > hi) return quotedItem(item) + " is outside " + range;
            return std::string();
        },
        "in " + range, "number in " + range);
}

CLI::Validator oneOf(std::vector<std::string> names, const std::string& what) {
    std::string listed;
    for (const auto& n : names)
        listed += (listed.empty() ? "" : ",") + n;
    return CLI::Validator(
        [names = std::move(names), listed, what](std::string& item) {
            if (std::find(names.begin(), names.end(), item) != names.end()) return std::string();
            return "unknown " + what + " " + quotedItem(item) + " (known: " + listed + ")";
        },
        "", "one of " + listed);
}

CLI::Validator sizeWxH(int lo, int hi) {
    const CLI::Validator side = numberIn(lo, hi, true);
    return CLI::Validator(
        [side](std::string& item) {
            const std::vector<std::string> parts = CLI::detail::split(item, 'x');
            if (parts.size() != 2) return quotedItem(item) + " is not WIDTHxHEIGHT";
            for (std::string p : parts)
                if (std::string error = side(p); !error.empty()) return quotedItem(item) + ": " + error;
            return std::string();
        },
        "", "WxH");
}

std::array<int, 2> sideLengths(const std::string& wxh) {
    const std::vector<std::string> parts = CLI::detail::split(wxh, 'x');
    std::array<int, 2> sides{0, 0};
    if (parts.size() != 2 || !CLI::detail::lexical_cast(parts[0], sides[0]) ||
        !CLI::detail::lexical_cast(parts[1], sides[1]))
        throw std::logic_error("sideLengths: '" + wxh + "' did not pass sizeWxH");
    return sides;
}

CLI::Option* addVec3Option(CLI::App& cmd, const std::string& name, std::array<double, 3>& value,
                           const std::string& help) {
    const std::string shown = boundText(value[0]) + "," + boundText(value[1]) + "," + boundText(value[2]);
    return cmd.add_option(name, value, help)
        ->delimiter(',')
        ->check(finiteNumber())
        ->type_name("x,y,z")
        ->default_str(shown);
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
                                    ", as SCENE?model=N")
                     ->check(numberIn(1, 1'000'000, true));
    f.assemblyOpt =
        cmd.add_option("--assembly", f.assembly,
                       "Structure files: " + std::string(sceneParamHelp(Kind::Structure, "assembly")) +
                           ", as SCENE?assembly=N")
            ->check(numberIn(0, 1'000'000, true));
    f.cmd = &cmd;
    f.hideOpt =
        cmd.add_option("--hide", f.hide,
                       "Structure files: hide the atoms of a gemmi selection (/model/chain/residues/atoms, "
                       "e.g. /*/B, '(HOH)', [C]; or water, hydrogen); repeatable")
            ->type_name("SEL");
    f.showOpt =
        cmd.add_option("--show", f.show,
                       "Structure files: show a gemmi selection again (waters and hydrogens are hidden by "
                       "default: --show water); later --hide/--show win")
            ->type_name("SEL");
}

std::vector<StructureSelection> StructureFlags::selections() const {
    std::vector<StructureSelection> out;
    if (!cmd) return out;
    size_t nextHide = 0, nextShow = 0;
    for (const CLI::Option* o : cmd->parse_order()) {
        if (o == hideOpt && nextHide < hide.size()) out.push_back({hide[nextHide++], false, "--hide"});
        if (o == showOpt && nextShow < show.size()) out.push_back({show[nextShow++], true, "--show"});
    }
    return out;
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
    // The values passed the flags' ranges (addStructureOptions) when they were parsed.
    const auto add = [&](const char* name, const std::string& key, int value) {
        const auto it = spec.params.find(key);
        if (it != spec.params.end() && it->second != std::to_string(value))
            throw UsageError(std::string(name) + " " + std::to_string(value) + " disagrees with " + key +
                             "=" + it->second + " in --scene " + scene);
        if (it == spec.params.end())
            out += (out.find('?') == std::string::npos ? "?" : "&") + key + "=" + std::to_string(value);
    };
    if (model) add("--model", "model", f.model);
    if (assembly) add("--assembly", "assembly", f.assembly);
    return out;
}

std::filesystem::path resolvePresetPath(const std::string& arg, const std::string& prefix) {
    try {
        return resolvePreset(arg);
    } catch (const std::invalid_argument& e) {
        throw UsageError(prefix + arg + ": " + e.what());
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
        for (const auto& n : def.flagNames())
            names += (names.empty() ? "" : ",") + n;
        std::string help(def.description);
        if (!def.unit.empty()) help += " (" + std::string(def.unit) + ")";
        if (def.kind == ParamKind::Color) help += "; #rrggbb is sRGB";
        CLI::Option* opt =
            cmd.add_option_function<std::string>(
                   names, [&flags, name](const std::string& v) { flags.params[name] = v; }, help)
                ->type_name(def.typeName())
                ->group("Shading parameters");
        // Numbers are range-checked as they are parsed, like every other numeric flag (the type
        // name already shows the range); the table checks again, and the rest, in settingsFrom.
        if (def.kind == ParamKind::Float || def.kind == ParamKind::Int)
            opt->check(numberIn(def.min, def.max).description(""));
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
            throw UsageError(def->flag() + " " + text + ": " + std::string(e.what()).substr(name.size() + 2));
        }
    }
    return s;
}

size_t peakHostBytes() {
    return semshade::peakHostBytes();
}

void refuseCollidingOutputs(const std::vector<io::NamedOutput>& outputs,
                            const std::vector<io::NamedOutput>& inputs) {
    if (const std::string collision = io::collidingOutputs(outputs, inputs); !collision.empty())
        throw UsageError(collision);
}

} // namespace semshade::cli
