// Standard preset folders over the one search path (PresetLibrary.hpp).
#include "preset/PresetLibrary.hpp"

#include "io/InstallPaths.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <system_error>

namespace semshade {
namespace fs = std::filesystem;

fs::path shippedPresetDir() {
    return dataDir() / "presets";
}

fs::path shippedPresetPath(const std::string& name) {
    return PresetSearchPath::shippedOnly().candidate(name, PresetOrigin::Shipped);
}

fs::path userPresetDir() {
    return userDataDir() / "presets";
}

fs::path userPresetPath(const std::string& name) {
    return userPresetDir() / (presetStem(name) + ".json");
}

std::vector<PresetEntry> listPresets() {
    return PresetSearchPath::standard().list();
}

fs::path resolvePreset(const std::string& arg) {
    return PresetSearchPath::standard().resolve(arg);
}

bool isShippedPreset(const fs::path& path) {
    std::error_code ec;
    const fs::path p = fs::weakly_canonical(path, ec);
    if (ec) return false;
    const fs::path dir = fs::weakly_canonical(shippedPresetDir(), ec);
    if (!ec && std::mismatch(dir.begin(), dir.end(), p.begin(), p.end()).first == dir.end()) return true;
    // The source tree's presets/ folder (what a build stages and installs): its parent holds
    // semshade's top-level CMakeLists.txt.
    if (p.parent_path().filename() != "presets") return false;
    std::ifstream top(p.parent_path().parent_path() / "CMakeLists.txt");
    const std::string head((std::istreambuf_iterator<char>(top)), std::istreambuf_iterator<char>());
    return head.find("project(semshade") != std::string::npos;
}

} // namespace semshade
