// The one runtime search path for presets. A preset argument is an existing file, or a bare
// name looked up in an ordered list of folders (the user's presets before the shipped ones);
// listing, resolving and "is this read-only" all walk the same list, so the CLI, the studio
// and the benches cannot disagree about which file a name means.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace semshade {

enum class PresetOrigin { User, Shipped };

struct PresetEntry {
    std::string name; ///< file stem: what --preset takes
    std::filesystem::path path;
    PresetOrigin origin;
    bool shadowed = false; ///< hidden by an earlier folder's preset of the same name
};

class PresetSearchPath {
  public:
    struct Folder {
        std::filesystem::path dir;
        PresetOrigin origin;
    };
    /// Folders in lookup order: the first holding NAME.json wins.
    explicit PresetSearchPath(std::vector<Folder> folders) : folders_(std::move(folders)) {}
    /// User presets ($XDG_DATA_HOME/semshade/presets), then the shipped ones.
    static PresetSearchPath standard();
    /// Shipped presets only: the benches' fixed stages must not change with a user's files.
    static PresetSearchPath shippedOnly();

    const std::vector<Folder>& folders() const { return folders_; }
    /// An existing directory entry (returned as given), or the first NAME.json on the path
    /// ("ssao-baseline", with or without ".json"). Throws std::invalid_argument: "no such file
    /// or preset 'x' (did you mean 'y'?); 'semshade preset list' shows the presets".
    std::filesystem::path resolve(const std::string& nameOrPath) const;
    /// Every preset on the path, folder by folder, each folder sorted by name.
    std::vector<PresetEntry> list() const;
    /// Where NAME.json would be in the first folder of `origin` (may not exist; empty path when
    /// the search path has no such folder).
    std::filesystem::path candidate(const std::string& name, PresetOrigin origin) const;

  private:
    std::vector<Folder> folders_;
};

/// "x.json" -> "x"; anything else unchanged.
std::string presetStem(const std::string& name);

} // namespace semshade
