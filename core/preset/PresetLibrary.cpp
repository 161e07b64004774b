#include "preset/PresetLibrary.hpp"

#include "io/DidYouMean.hpp"
#include "io/InputFile.hpp"
#include "io/InstallPaths.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <system_error>

namespace semshade {
namespace fs = std::filesystem;
namespace {

std::vector<PresetEntry> presetsIn(const fs::path& dir, PresetOrigin origin) {
    std::vector<PresetEntry> out;
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        const fs::path& p = it->path();
        if (p.extension() == ".json" && it->is_regular_file(ec)) out.push_back({p.stem().string(), p, origin});
    }
    std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
    return out;
}

// A bare name: no directory part, optionally ending in ".json".
bool isBareName(const std::string& s) { return !s.empty() && s.find('/') == std::string::npos && s != "." && s != ".."; }

std::string stemOf(const std::string& s) {
    return s.size() > 5 && s.ends_with(".json") ? s.substr(0, s.size() - 5) : s;
}

} // namespace

fs::path shippedPresetDir() { return dataDir() / "presets"; }

fs::path shippedPresetPath(const std::string& name) { return shippedPresetDir() / (stemOf(name) + ".json"); }

fs::path userPresetDir() { return userDataDir() / "presets"; }

fs::path userPresetPath(const std::string& name) { return userPresetDir() / (stemOf(name) + ".json"); }

std::vector<PresetEntry> listPresets() {
    std::vector<PresetEntry> all = presetsIn(userPresetDir(), PresetOrigin::User);
    const size_t users = all.size();
    for (PresetEntry e : presetsIn(shippedPresetDir(), PresetOrigin::Shipped)) {
        e.shadowed = std::any_of(all.begin(), all.begin() + long(users), [&](const auto& u) { return u.name == e.name; });
        all.push_back(std::move(e));
    }
    return all;
}

fs::path resolvePreset(const std::string& arg) {
    std::error_code ec;
    // Anything that exists as a directory entry (a dangling or looping link included) is a
    // path: loading says what is wrong with it.
    const fs::file_type type = fs::symlink_status(arg, ec).type();
    if (type != fs::file_type::not_found && type != fs::file_type::none) return arg;
    if (isBareName(arg)) {
        const std::string name = stemOf(arg);
        for (const fs::path& dir : {userPresetDir(), shippedPresetDir()}) {
            const fs::path p = dir / (name + ".json");
            if (fs::exists(p, ec)) return p;
        }
    }
    std::vector<std::string> names;
    for (const auto& e : listPresets()) names.push_back(e.name);
    const std::string close = io::closestName(stemOf(fs::path(arg).filename().string()), names);
    throw std::invalid_argument("no such file or preset '" + io::quoteForMessage(arg, 200) + "'" +
                                (close.empty() ? "" : " (did you mean '" + close + "'?)") +
                                "; 'semshade preset list' shows the presets");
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
