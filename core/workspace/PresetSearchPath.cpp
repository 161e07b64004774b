// The preset search path (PresetSearchPath.hpp): resolving names, listing, the standard folders.
#include "workspace/PresetSearchPath.hpp"

#include "io/DidYouMean.hpp"
#include "io/InputFile.hpp"
#include "io/InstallPaths.hpp"

#include <algorithm>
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
        if (p.extension() == ".json" && it->is_regular_file(ec))
            out.push_back({p.stem().string(), p, origin});
    }
    std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
    return out;
}

// A bare name: no directory part, optionally ending in ".json".
bool isBareName(const std::string& s) {
    return !s.empty() && s.find('/') == std::string::npos && s != "." && s != "..";
}

} // namespace

std::string presetStem(const std::string& s) {
    return s.size() > 5 && s.ends_with(".json") ? s.substr(0, s.size() - 5) : s;
}

PresetSearchPath PresetSearchPath::standard() {
    return PresetSearchPath(
        {{userDataDir() / "presets", PresetOrigin::User}, {dataDir() / "presets", PresetOrigin::Shipped}});
}

PresetSearchPath PresetSearchPath::shippedOnly() {
    return PresetSearchPath({{dataDir() / "presets", PresetOrigin::Shipped}});
}

fs::path PresetSearchPath::candidate(const std::string& name, PresetOrigin origin) const {
    for (const Folder& f : folders_)
        if (f.origin == origin) return f.dir / (presetStem(name) + ".json");
    return {};
}

std::vector<PresetEntry> PresetSearchPath::list() const {
    std::vector<PresetEntry> all;
    for (const Folder& f : folders_) {
        const size_t before = all.size();
        for (PresetEntry e : presetsIn(f.dir, f.origin)) {
            e.shadowed = std::any_of(all.begin(), all.begin() + long(before),
                                     [&](const PresetEntry& u) { return u.name == e.name; });
            all.push_back(std::move(e));
        }
    }
    return all;
}

fs::path PresetSearchPath::resolve(const std::string& arg) const {
    std::error_code ec;
    // Anything that exists as a directory entry (a dangling or looping link included) is a
    // path: loading says what is wrong with it.
    const fs::file_type type = fs::symlink_status(arg, ec).type();
    if (type != fs::file_type::not_found && type != fs::file_type::none) return arg;
    if (isBareName(arg)) {
        const std::string name = presetStem(arg);
        for (const Folder& f : folders_) {
            const fs::path p = f.dir / (name + ".json");
            if (fs::exists(p, ec)) return p;
        }
    }
    std::vector<std::string> names;
    for (const auto& e : list())
        names.push_back(e.name);
    const std::string close = io::closestName(presetStem(fs::path(arg).filename().string()), names);
    throw std::invalid_argument("no such file or preset '" + io::quoteForMessage(arg, 200) + "'" +
                                (close.empty() ? "" : " (did you mean '" + close + "'?)") +
                                "; 'semshade preset list' shows the presets");
}

} // namespace semshade
