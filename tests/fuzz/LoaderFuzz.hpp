// The readers as the fuzz targets call them, shared by the libFuzzer executables
// (-DSEMSHADE_FUZZ=ON, clang) and the replay test of the normal build (fuzz_replay_test.cpp),
// so a kept crasher is replayed through exactly the code that found it.
//
// Contract: every input either loads or throws std::invalid_argument (the CLI: a CLI11 parse
// error) with a one-line message that names the input (messageProblem); anything else
// (another exception, a crash, a sanitizer report, a hang) is a bug. The image target also
// fails on a wrong success: a NaN or infinite clutter score or map value, or an image the
// reader accepted although its decoder reported an error.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace semshade::fuzz {

enum class Target { Preset, Scene, Recipe, Pdb, Mmcif, Image, SceneSpec, Cli };

/// Every target with its folder name under tests/data/fuzz/ ("preset", "scene", ..., "image",
/// "scenespec", "cli"); also the fuzz executables' names (fuzz_<name>).
const std::vector<std::pair<Target, std::string>>& targets();

/// The label the loaders name in their messages for this target ("fuzz.pdb", ...).
std::string labelOf(Target target);

/// Loads the bytes; nullopt when they load, else the loader's message. Rethrows anything that
/// is not std::invalid_argument; throws std::logic_error for a wrong success (see above).
///   Image: the bytes as a file (any format OIIO knows, found by content) read and measured as
///          `semshade clutter` does (metrics::readClutterImage, featureCongestion).
///   SceneSpec: the bytes as a --scene value, resolved but not built (resolveSceneSpec).
///   Cli: the bytes split at NUL and newline into semshade's arguments, parsed by the CLI's own
///        command line (app/cli/CommandLine.hpp) without running the command; the message is
///        the line main prints.
std::optional<std::string> load(Target target, const uint8_t* data, size_t size);

/// Why `message` (from load) breaks the contract: "" when it is one line, at most 400 bytes,
/// free of control characters, and names the input (the label; the CLI's line starts with
/// "semshade: error: ", a scene spec's names the scene).
std::string messageProblem(Target target, const std::string& message);

/// Pixels a fuzzed image may have: the measure is legitimately slow for the real limit
/// (io::kMaxImagePixels), and the fuzzer wants many executions per second.
constexpr size_t kFuzzImagePixels = 64 * 64;

/// The image and CLI targets (FrontEndFuzz.cpp).
std::optional<std::string> loadImage(const uint8_t* data, size_t size);
std::optional<std::string> parseArguments(const uint8_t* data, size_t size);

/// Molecules a fuzzed recipe may ask for: packing is legitimately slow for the real limit
/// (CellpackRecipe.hpp), and the fuzzer wants many executions per second.
constexpr long long kFuzzRecipeMolecules = 500;
/// Å^3 per stand-in sphere in fuzzed recipes: coarse, so a big molecule is not millions of spheres.
constexpr double kFuzzRecipeAtomVolume = 1000.0;

} // namespace semshade::fuzz
