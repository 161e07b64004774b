// Hostile input, below the CLI: the packer's give-up rule and the recipe's refusal or partial
// pack, gzip inflation against zlib's own deflate, PDB coordinate columns, scene-spec numbers,
// preset checks that `render` also makes, and the escaping of message text.
#include "io/InputFile.hpp"
#include "io/OneLine.hpp"
#include "preset/Preset.hpp"
#include "scene/CellpackRecipe.hpp"
#include "scene/Packer.hpp"
#include "scene/ProceduralMolecule.hpp"
#include "scene/SceneSource.hpp"
#include "scene/StructureImport.hpp"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>
#include <zlib.h>

namespace semshade {
namespace {

namespace fs = std::filesystem;

template <typename F> std::string errorOf(F&& f) {
    try {
        f();
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "(no error)";
}

/// One gzip member of `text`, made by zlib's deflate (the independent side of the inflater).
std::string gzipOf(const std::string& text) {
    z_stream z{};
    EXPECT_EQ(deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY), Z_OK);
    std::string out(deflateBound(&z, uLong(text.size())) + 64, '\0');
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
    z.avail_in = uInt(text.size());
    z.next_out = reinterpret_cast<Bytef*>(out.data());
    z.avail_out = uInt(out.size());
    EXPECT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
    out.resize(z.total_out);
    deflateEnd(&z);
    return out;
}

fs::path writeTemp(const std::string& name, const std::string& bytes) {
    const fs::path p =
        fs::temp_directory_path() / ("semshade-limits-" + std::to_string(getpid()) + "-" + name);
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
}

/// A scene with one template of `radius` Å (one sphere) and a node to pack into.
Scene oneBallScene(double radius) {
    Scene s;
    s.addNode("box");
    MoleculeTemplate t;
    t.name = "ball";
    t.atoms.push_back({0.0f, 0.0f, 0.0f, float(radius)});
    t.colors.push_back(0);
    s.templates.push_back(t);
    s.finalize();
    return s;
}

TEST(PackerLimits, AFullVolumeGivesUpAfterTheConsecutiveFailuresAsked) {
    // A 100 Å box holds at most (100/20)^3 = 125 balls of radius 10 in a cubic lattice and far
    // fewer at random; 5,000 asked.
    Scene s = oneBallScene(10.0);
    Packer packer(s);
    PackRequest r;
    r.count = 5000;
    r.attempts = 50;
    r.giveUpAfter = 8;
    r.volume = boxVolume(glm::dvec3(-50.0), glm::dvec3(50.0));
    Rng rng(3);
    const auto out = packer.pack({r}, rng);
    EXPECT_TRUE(out[0].gaveUp);
    EXPECT_GT(out[0].placed, 20);
    EXPECT_LT(out[0].placed, 125);
    EXPECT_EQ(s.instances.size(), size_t(out[0].placed));

    // Without the rule every copy is tried: the same seed places at least as many.
    Scene s2 = oneBallScene(10.0);
    Packer packer2(s2);
    r.giveUpAfter = 0;
    Rng rng2(3);
    const auto all = packer2.pack({r}, rng2);
    EXPECT_FALSE(all[0].gaveUp);
    EXPECT_GE(all[0].placed, out[0].placed);
    EXPECT_LT(all[0].placed, 125);
}

TEST(PackerLimits, StopAtFirstGiveUpEndsThePackOtherwiseOthersGoOn) {
    const auto pack = [](bool stop) {
        Scene s = oneBallScene(10.0);
        MoleculeTemplate small = s.templates[0];
        small.name = "small";
        small.atoms[0].w = 2.0f; // smaller size class: packed after the balls
        s.templates.push_back(small);
        s.finalize();
        Packer packer(s);
        PackRequest big;
        big.count = 5000;
        big.attempts = 30;
        big.giveUpAfter = 4;
        big.volume = boxVolume(glm::dvec3(-50.0), glm::dvec3(50.0));
        PackRequest tiny = big;
        tiny.templateIndex = 1;
        tiny.count = 10;
        tiny.volume = boxVolume(glm::dvec3(200.0), glm::dvec3(300.0)); // empty space elsewhere
        Rng rng(5);
        return packer.pack({big, tiny}, rng, nullptr, stop);
    };
    const auto goOn = pack(false);
    EXPECT_TRUE(goOn[0].gaveUp);
    EXPECT_EQ(goOn[1].placed, 10);
    const auto stop = pack(true);
    EXPECT_TRUE(stop[0].gaveUp);
    EXPECT_EQ(stop[0].placed, goOn[0].placed);
    EXPECT_EQ(stop[1].placed, 0);
}

nlohmann::json overfullRecipe() {
    return nlohmann::json::parse(R"({"format_version": "2.1", "name": "overfull",
        "bounding_box": [[0, 0, 0], [200, 200, 200]], "objects": {"ball": {"radius": 14}},
        "composition": {"space": {"regions": {"interior": [{"object": "ball", "count": 20000}]}}}})");
}

TEST(RecipeLimits, AnOverfullRecipeIsRefusedNamingTheCount) {
    const std::string what = errorOf([] { packCellpackRecipe(overfullRecipe(), "o.json"); });
    EXPECT_NE(what.find("o.json: /composition/space/regions/interior/0/count: no room for 'ball' in space"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("of 20,000"), std::string::npos) << what;
    EXPECT_NE(what.find("partial=1"), std::string::npos) << what;
}

TEST(RecipeLimits, PartialKeepsWhatFitsAndWarns) {
    RecipeOptions o;
    o.allowPartial = true;
    std::vector<RecipeCount> counts;
    const Scene s = packCellpackRecipe(overfullRecipe(), "o.json", o, &counts);
    ASSERT_EQ(counts.size(), 1u);
    EXPECT_EQ(counts[0].requested, 20000);
    EXPECT_GT(counts[0].placed, 50);
    // (200/28)^3 = 364 balls in a cubic lattice; random sequential packing reaches ~half that.
    EXPECT_LT(counts[0].placed, 364);
    EXPECT_EQ(s.instances.size(), size_t(counts[0].placed));
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_NE(s.warnings[0].find("'ball' in space"), std::string::npos) << s.warnings[0];
    EXPECT_NE(s.warnings[0].find("of 20,000 (/composition/space/regions/interior/0/count)"),
              std::string::npos)
        << s.warnings[0];
}

TEST(RecipeLimits, ARecipeThatFitsHasNoWarning) {
    const Scene s =
        loadScene((fs::path(SEMSHADE_SOURCE_DIR) / "tests/data/recipes/small-recipe.json").string());
    EXPECT_TRUE(s.warnings.empty());
}

TEST(InputLimits, GzipInflatesWhatDeflateMadeAndRefusesCutStreams) {
    std::string text;
    for (int i = 0; i < 5000; ++i)
        text += "line " + std::to_string(i * 7919 % 10007) + "\n";
    const std::string gz = gzipOf(text);
    const fs::path whole = writeTemp("whole.gz", gz);
    EXPECT_EQ(io::readMaybeGzippedInputFile(whole, "test file", 1 << 20, 1 << 20), text);
    // Two members are one text (gzip allows concatenation).
    const fs::path two = writeTemp("two.gz", gz + gzipOf("tail\n"));
    EXPECT_EQ(io::readMaybeGzippedInputFile(two, "test file", 1 << 20, 1 << 20), text + "tail\n");
    // Not gzip: the bytes as they are.
    const fs::path plain = writeTemp("plain.txt", text);
    EXPECT_EQ(io::readMaybeGzippedInputFile(plain, "test file", 1 << 20, 1 << 20), text);
    const fs::path cut = writeTemp("cut.gz", gz.substr(0, gz.size() / 2));
    EXPECT_NE(errorOf([&] {
                  io::readMaybeGzippedInputFile(cut, "test file", 1 << 20, 1 << 20);
              }).find("cut.gz: gzip data truncated at byte"),
              std::string::npos);
    EXPECT_NE(errorOf([&] {
                  io::readMaybeGzippedInputFile(whole, "test file", 1 << 20, 1000);
              }).find("inflates to more than the limit of 1000 bytes"),
              std::string::npos);
    for (const auto& p : {whole, two, plain, cut})
        fs::remove(p);
}

TEST(InputLimits, PdbCoordinatesMustBeWholeNumbers) {
    const auto line = [](const std::string& x) {
        return "ATOM      1  N   GLY A   1    " + x + "   2.000   3.000  1.00 20.00           N\nEND\n";
    };
    const Scene ok = importStructureText(line("   1.000"), "ok.pdb", false);
    EXPECT_EQ(ok.atomCount(), 1u);
    for (const std::string bad : {" abc.def", "  1.5x00", "        "}) {
        const std::string what = errorOf([&] { importStructureText(line(bad), "bad.pdb", false); });
        EXPECT_NE(what.find("bad.pdb: line 1, columns 31-38: x coordinate"), std::string::npos) << what;
    }
}

TEST(InputLimits, SceneSpecNumbersNameTheParameterAndRange) {
    EXPECT_NE(errorOf([] {
                  loadScene("builtin:spheres?atoms=1000000000000");
              }).find("parameter atoms='1000000000000' is outside [1, 50000000]"),
              std::string::npos);
    EXPECT_NE(errorOf([] {
                  loadScene("builtin:sphere?radius=nan");
              }).find("parameter radius='nan' is outside [0.001, 1e+06]"),
              std::string::npos);
    EXPECT_NE(
        errorOf([] { loadScene("builtin:sphere?radius=2x"); }).find("parameter radius='2x' is not a number"),
        std::string::npos);
}

TEST(InputLimits, PresetsRefuseWhatRenderRefuses) {
    EXPECT_NE(
        errorOf([] { parsePreset(R"({"version": 1, "levels": {"thresholds": [900, 300, 300]}})", "p.json"); })
            .find("p.json: /levels/thresholds: must be strictly descending, but element 2 "
                  "(300) is not below element 1 (300)"),
        std::string::npos);
    EXPECT_NO_THROW(parsePreset(R"({"version": 1, "levels": {"thresholds": [900, 300, 30]}})", "p.json"));
    EXPECT_NE(errorOf([] {
                  parsePreset(R"({"version": 1, "camera": {"bookmarks": [{"name": "a", "distance": 5,
                      "view_dir": [0, 0, -1], "up": [0, 0, 3]}]}})",
                              "p.json");
              }).find("p.json: /camera/bookmarks/0/up: parallel to view_dir"),
              std::string::npos);
}

TEST(InputLimits, MessagesEscapeControlBytesAndBrokenUtf8) {
    EXPECT_EQ(io::oneLine("a\nb\tc\x1b[2J"), "a\\nb\\tc\\x1b[2J");
    EXPECT_EQ(io::oneLine(std::string("x\0y", 3)), "x\\x00y");
    EXPECT_EQ(io::oneLine("5 \xc3\x85"), "5 \xc3\x85");                   // Å stays
    EXPECT_EQ(io::oneLine("\x89PNG"), "\\x89PNG");                        // binary
    EXPECT_EQ(io::oneLine("\xc0\xaf"), "\\xc0\\xaf");                     // overlong '/'
    EXPECT_EQ(io::oneLine("\xed\xa0\x80"), "\\xed\\xa0\\x80");            // a surrogate
    EXPECT_EQ(io::oneLine("\xe2\x82"), "\\xe2\\x82");                     // cut short
    EXPECT_EQ(io::oneLine("\xf0\x9f\x94\xac ok"), "\xf0\x9f\x94\xac ok"); // 4 bytes
}

} // namespace
} // namespace semshade
