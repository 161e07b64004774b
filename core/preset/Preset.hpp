// Presets: versioned JSON generated from and validated against the parameter table.
// Layout: {"version": 1, "occlusion": {"samples": 16, ...}, ..., "regions": {"virion/capsid":
// {"casts_occlusion": false, ...}}, "camera": {"bookmarks": [{"name", "distance", "view_dir",
// "up"}]}}. Partial files take defaults. Unknown keys, wrong types
// and out-of-range values are errors naming the JSON path and the allowed range.
#pragma once

#include "preset/Settings.hpp"

#include <cstdint>
#include <filesystem>
#include <string>

namespace semshade {

constexpr int kPresetVersion = 1;
/// Largest preset file read (a preset with 300,000 region entries is ~11 MB).
constexpr uint64_t kMaxPresetBytes = uint64_t(64) << 20;

/// Parses preset text; `source` names the file in messages ("presets/x.json: /occlusion/samples: ...").
Settings parsePreset(const std::string& text, const std::string& source, Settings base = Settings{});
Settings loadPreset(const std::filesystem::path& path, Settings base = Settings{});

/// Every parameter (defaults included) and every region flag, keys in table order.
std::string presetToJson(const Settings& s);
/// Atomic: temporary file, fsync, rename.
void savePreset(const std::filesystem::path& path, const Settings& s);

} // namespace semshade
