// The preset search path: shipped presets staged beside the test binary (build/share/semshade,
// the same relative place as an install), user presets under XDG_DATA_HOME found first, names
// with and without .json, did-you-mean for typos, and what counts as read-only.
#include "io/DidYouMean.hpp"
#include "io/InstallPaths.hpp"
#include "preset/Preset.hpp"
#include "preset/PresetLibrary.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>

using namespace semshade;
namespace fs = std::filesystem;

namespace {

// A private XDG_DATA_HOME for one test, restored afterwards.
struct UserDataHome {
    fs::path dir;
    std::string previous;
    bool had = false;
    UserDataHome() {
        dir = fs::temp_directory_path() / ("semshade-presets-" + std::to_string(::getpid()));
        fs::remove_all(dir);
        fs::create_directories(dir);
        if (const char* p = std::getenv("XDG_DATA_HOME")) previous = p, had = true;
        ::setenv("XDG_DATA_HOME", dir.c_str(), 1);
    }
    ~UserDataHome() {
        if (had)
            ::setenv("XDG_DATA_HOME", previous.c_str(), 1);
        else
            ::unsetenv("XDG_DATA_HOME");
        fs::remove_all(dir);
    }
};

} // namespace

TEST(PresetLibrary, ShippedPresetsAreStagedBesideTheExecutable) {
    EXPECT_EQ(shippedPresetDir(),
              (executableDir() / ".." / "share" / "semshade" / "presets").lexically_normal());
    // Every source preset is staged, byte for byte.
    int count = 0;
    for (const auto& e : fs::directory_iterator(SEMSHADE_SOURCE_DIR "/presets")) {
        const fs::path staged = shippedPresetDir() / e.path().filename();
        ASSERT_TRUE(fs::exists(staged)) << staged;
        EXPECT_EQ(fs::file_size(staged), fs::file_size(e.path())) << staged;
        ++count;
    }
    EXPECT_GE(count, 11);
}

TEST(PresetLibrary, NamesResolveUserFirstThenShipped) {
    UserDataHome home;
    EXPECT_EQ(userPresetDir(), home.dir / "semshade" / "presets");
    EXPECT_EQ(resolvePreset("semantic"), shippedPresetDir() / "semantic.json");
    EXPECT_EQ(resolvePreset("semantic.json"), shippedPresetDir() / "semantic.json");
    // A user preset of the same name comes first; the shipped one is listed as shadowed.
    fs::create_directories(userPresetDir());
    savePreset(userPresetPath("semantic"), loadPreset(shippedPresetDir() / "flat.json"));
    EXPECT_EQ(resolvePreset("semantic"), userPresetDir() / "semantic.json");
    EXPECT_EQ(shippedPresetPath("semantic"), shippedPresetDir() / "semantic.json");
    int users = 0, shadowed = 0;
    for (const auto& e : listPresets()) {
        users += e.origin == PresetOrigin::User;
        shadowed += e.shadowed;
        if (e.shadowed) {
            EXPECT_EQ(e.name, "semantic");
        }
    }
    EXPECT_EQ(users, 1);
    EXPECT_EQ(shadowed, 1);
    // A path is taken as it is, even where a name would resolve elsewhere.
    EXPECT_EQ(resolvePreset((shippedPresetDir() / "semantic.json").string()),
              shippedPresetDir() / "semantic.json");
}

TEST(PresetLibrary, UnknownNamesSuggestTheClosest) {
    UserDataHome home;
    try {
        resolvePreset("semantik");
        FAIL() << "no error";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("did you mean 'semantic'?"), std::string::npos) << e.what();
    }
    try {
        resolvePreset("zzzzzzzzzzzz");
        FAIL() << "no error";
    } catch (const std::invalid_argument& e) {
        EXPECT_EQ(std::string(e.what()).find("did you mean"), std::string::npos) << e.what();
    }
    EXPECT_THROW(resolvePreset("some/dir/semantic"), std::invalid_argument); // not a name, not a file
}

TEST(PresetLibrary, ShippedAndSourcePresetsAreReadOnly) {
    UserDataHome home;
    EXPECT_TRUE(isShippedPreset(shippedPresetDir() / "semantic.json"));
    EXPECT_TRUE(isShippedPreset(fs::path(SEMSHADE_SOURCE_DIR) / "presets" / "semantic.json"));
    EXPECT_FALSE(isShippedPreset(userPresetPath("semantic")));
    EXPECT_FALSE(isShippedPreset(home.dir / "presets" / "x.json")); // a "presets" folder of no source tree
}

TEST(DidYouMean, EditDistanceAndThreshold) {
    EXPECT_EQ(io::editDistance("kitten", "sitting"), 3u);
    EXPECT_EQ(io::editDistance("", "abc"), 3u);
    EXPECT_EQ(io::closestName("--scen", {"--scene", "--seed"}), "--scene");
    EXPECT_EQ(io::closestName("render", {"devices", "bench"}), "");
    EXPECT_EQ(io::closestName("abcd", {"abxy"}, 1), "");
    EXPECT_EQ(io::closestName("abcd", {"abxy"}, 2), "abxy");
}
