// Small helpers shared by the CLI subcommands.
#pragma once

#include "io/OutputSet.hpp"
#include "preset/Settings.hpp"

#include <CLI/CLI.hpp>
#include <array>
#include <filesystem>
#include <glm/glm.hpp>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace semshade::cli {

/// A flag or argument the user got wrong (exit status 2); runtime failures stay other exceptions.
struct UsageError : std::invalid_argument {
    using std::invalid_argument::invalid_argument;
};

/// The one-line message for a CLI11 parse error in `cmd` (the deepest subcommand chosen): an
/// unknown option or command names itself and the closest valid one ("did you mean --fov?").
std::string usageMessage(const CLI::App& cmd, const CLI::ParseError& error);

/// Gives every option still typed TEXT in `app` and its subcommands the name of what it takes
/// (SPEC, FILE, NAME, ...), so --help says what to write; one table for all commands.
void nameTextTypes(CLI::App& app);

// Value kinds of the flags, as CLI11 validators: CLI11 splits lists and x,y,z / WxH at their
// delimiter, runs the validator on each item before converting it, and a bad value fails the
// parse with one line, "--flag VALUE: 'ITEM' is ..." (usageMessage), exit status 2.

/// A finite decimal number (no nan, inf or hex).
CLI::Validator finiteNumber();
/// A number in [lo, hi]; `integer`: a whole number.
CLI::Validator numberIn(double lo, double hi, bool integer = false);
/// One of `names`; the message lists them, naming an item a `what` ("buffer", "view").
CLI::Validator oneOf(std::vector<std::string> names, const std::string& what);
/// WIDTHxHEIGHT, each side a whole number in [lo, hi] (an item of a list of sizes).
CLI::Validator sizeWxH(int lo, int hi);
/// The two sides of an item sizeWxH accepted.
std::array<int, 2> sideLengths(const std::string& wxh);

/// What the user wrote for `opt` (its items joined at its delimiter): "96x54", "0,1,0".
std::string givenValue(const CLI::Option& opt);

/// --NAME x,y,z into `value`: three finite numbers (CLI11 splits at the commas).
CLI::Option* addVec3Option(CLI::App& cmd, const std::string& name, std::array<double, 3>& value,
                           const std::string& help);
inline glm::dvec3 toVec3(const std::array<double, 3>& v) {
    return {v[0], v[1], v[2]};
}

/// Adds --device to a subcommand (index or name substring; see `semshade devices`).
void addDeviceOption(CLI::App& cmd, std::string& spec);

/// --model N and --assembly N of render, info and export-scene: the flags of a structure
/// file's scene-spec parameters (file.cif?model=N&assembly=N), mapped onto that same code.
struct StructureFlags {
    int model = 1, assembly = 0;
    CLI::Option* modelOpt = nullptr;
    CLI::Option* assemblyOpt = nullptr;
    std::vector<std::string> hide, show; ///< --hide SEL, --show SEL (gemmi selections)
    CLI::Option* hideOpt = nullptr;
    CLI::Option* showOpt = nullptr;
    CLI::App* cmd = nullptr;
    /// --hide and --show in command-line order (the last rule matching an atom decides).
    std::vector<StructureSelection> selections() const;
};
void addStructureOptions(CLI::App& cmd, StructureFlags& flags);
/// The scene spec with the given flags appended as parameters; throws std::invalid_argument
/// naming the flag when the scene is no structure file, a value is out of range, or the spec
/// already sets the parameter to another value.
std::string withStructureFlags(const std::string& scene, const StructureFlags& flags);

/// The shading flags of render and bench passes: --preset, --quality and one flag per
/// parameter of the table (--shading is shading.mode's), applied in that order onto the defaults.
struct SettingsFlags {
    std::string preset, quality;
    std::map<std::string, std::string> params; ///< table name → text, from the generated flags
};
void addSettingsOptions(CLI::App& cmd, SettingsFlags& flags);
/// Defaults → preset → quality level → individual parameter flags; throws
/// std::invalid_argument naming the flag.
Settings settingsFrom(const SettingsFlags& flags);
/// A preset argument is a path, or the name of a preset on the standard search path
/// ("ssao-baseline"); an unknown one is a UsageError "PREFIXARG: no such file or preset ...".
std::filesystem::path resolvePresetPath(const std::string& arg, const std::string& prefix = "--preset ");

/// Every output of a command is its own file, and none is a file the command reads: throws
/// UsageError ("out.png: --stats is the same file as --out") before any work is spent. The one
/// check of render, clutter and the benches (io::collidingOutputs).
void refuseCollidingOutputs(const std::vector<io::NamedOutput>& outputs,
                            const std::vector<io::NamedOutput>& inputs = {});

/// Peak resident host memory of this process so far, in bytes.
size_t peakHostBytes();

} // namespace semshade::cli
