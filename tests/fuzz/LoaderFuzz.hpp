// The loaders as the fuzz targets call them, shared by the libFuzzer executables
// (-DSEMSHADE_FUZZ=ON, clang) and the replay test of the normal build (fuzz_replay_test.cpp),
// so a kept crasher is replayed through exactly the code that found it.
//
// Contract: every input either loads or throws std::invalid_argument with a one-line message
// that starts with the label; anything else (another exception, a crash, a sanitizer report,
// a hang) is a bug.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace semshade::fuzz {

enum class Target { Preset, Scene, Recipe, Pdb, Mmcif };

/// Every target with its folder name under tests/data/fuzz/ ("preset", "scene", ...).
const std::vector<std::pair<Target, std::string>>& targets();

/// The label the loaders name in their messages for this target ("fuzz.pdb", ...).
std::string labelOf(Target target);

/// Loads the bytes; nullopt when they load, else the loader's message. Rethrows anything that
/// is not std::invalid_argument.
std::optional<std::string> load(Target target, const uint8_t* data, size_t size);

/// Molecules a fuzzed recipe may ask for: packing is legitimately slow for the real limit
/// (CellpackRecipe.hpp), and the fuzzer wants many executions per second.
constexpr long long kFuzzRecipeMolecules = 500;
/// Å^3 per stand-in sphere in fuzzed recipes: coarse, so a big molecule is not millions of spheres.
constexpr double kFuzzRecipeAtomVolume = 1000.0;

} // namespace semshade::fuzz
