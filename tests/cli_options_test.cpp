// The CLI's option tree (app/cli/CommandLine): every option says in --help what it takes (no
// CLI11 "TEXT"), and values are checked by the CLI11 validators at parse time, each bad value
// one line naming the flag, the value given and what is wrong with it.
#include "CliUtil.hpp"
#include "CommandLine.hpp"

#include <gtest/gtest.h>
#include <optional>
#include <string>
#include <vector>

namespace semshade::cli {
namespace {

void collectTypeNames(const CLI::App& app, const std::string& path,
                      std::vector<std::pair<std::string, std::string>>& out) {
    for (const CLI::Option* o : app.get_options()) {
        if (o->get_items_expected_max() == 0) continue; // flags take no value
        out.emplace_back(path + " " + o->get_name(), o->get_type_name());
    }
    for (const CLI::App* sub : app.get_subcommands({}))
        collectTypeNames(*sub, path + " " + sub->get_name(), out);
}

TEST(CliOptions, EveryValueOptionNamesWhatItTakes) {
    const auto cl = makeCommandLine();
    std::vector<std::pair<std::string, std::string>> options;
    collectTypeNames(cl->app, "semshade", options);
    ASSERT_GT(options.size(), 50u); // the whole tree, not one command
    for (const auto& [option, type] : options) {
        EXPECT_FALSE(type.empty()) << option;
        EXPECT_EQ(type.find("TEXT"), std::string::npos) << option << " is typed " << type;
    }
}

/// The error line for `args`, or nothing when they parse.
std::optional<std::string> parseError(std::vector<std::string> args) {
    args.insert(args.begin(), "semshade");
    std::vector<char*> argv;
    for (std::string& a : args)
        argv.push_back(a.data());
    const auto cl = makeCommandLine();
    try {
        cl->app.parse(int(argv.size()), argv.data());
    } catch (const CLI::ParseError& e) {
        return usageErrorLine(cl->app, e);
    }
    return std::nullopt;
}

TEST(CliOptions, BadValuesNameFlagValueAndProblem) {
    const std::vector<std::pair<std::vector<std::string>, std::string>> rows = {
        {{"render", "--out", "o.png", "--view-dir", "1,2"}, "--view-dir 1,2: 3 required"},
        {{"render", "--out", "o.png", "--view-dir", "1,nan,0"},
         "--view-dir 1,nan,0: 'nan' is not a finite number"},
        {{"render", "--out", "o.png", "--up", "0,1,0,4"}, "--up 0,1,0,4: At Most 3"},
        {{"render", "--out", "o.png", "--aov", "depth,bogus"},
         "--aov depth,bogus: unknown buffer 'bogus' (known: "},
        {{"info", "--model", "0"}, "--model 0: '0' is outside [1, 1000000]"},
        {{"info", "--assembly", "2.5"}, "--assembly 2.5: '2.5' is not a whole number"},
        {{"bench", "gbuffer", "--atoms", "1000,50000001"},
         "--atoms 1000,50000001: '50000001' is outside [1, 50000000]"},
        {{"experiment", "clutter-zoom", "--size", "96x"}, "--size 96x: '96x' is not WIDTHxHEIGHT"},
        {{"experiment", "clutter-zoom", "--size", "10x100"},
         "--size 10x100: '10x100': '10' is outside [16, 8192]"},
        {{"experiment", "clutter-zoom", "--size", "96x54x2"},
         "--size 96x54x2: '96x54x2' is not WIDTHxHEIGHT"},
        {{"experiment", "clutter-zoom", "--width", "9000"}, "--width 9000: '9000' is outside [16, 8192]"},
    };
    for (const auto& [args, needle] : rows) {
        const std::optional<std::string> line = parseError(args);
        ASSERT_TRUE(line.has_value()) << needle;
        EXPECT_NE(line->find(needle), std::string::npos) << *line;
        EXPECT_EQ(line->find('\n'), std::string::npos) << *line;
    }
}

TEST(CliOptions, GoodValuesParse) {
    EXPECT_EQ(parseError({"render", "--out", "o.png", "--view-dir", "1,-2.5,1e3", "--up", "0,0,1"}),
              std::nullopt);
    EXPECT_EQ(parseError({"render", "--out", "o.png", "--aov", "depth,normal,id"}), std::nullopt);
    EXPECT_EQ(parseError({"render", "--out", "o.png", "--aov", "depth,,id"}),
              std::nullopt); // empty items dropped
    EXPECT_EQ(parseError({"experiment", "clutter-zoom", "--size", "16x8192"}), std::nullopt);
    EXPECT_EQ(parseError({"bench", "gbuffer", "--atoms", "1,50000000"}), std::nullopt);
}

TEST(CliOptions, ValidatorsAloneAgreeWithTheirRanges) {
    std::string item = "8192x16";
    EXPECT_EQ(sizeWxH(16, 8192)(item), "");
    EXPECT_EQ(sideLengths(item), (std::array<int, 2>{8192, 16}));
    item = "8193x16";
    EXPECT_NE(sizeWxH(16, 8192)(item).find("'8193' is outside [16, 8192]"), std::string::npos);
    item = "0.1";
    EXPECT_EQ(numberIn(0.1, 179)(item), "");
    item = "179.01";
    EXPECT_EQ(numberIn(0.1, 179)(item), "'179.01' is outside [0.1, 179]");
    item = "inf";
    EXPECT_EQ(finiteNumber()(item), "'inf' is not a finite number");
}

} // namespace
} // namespace semshade::cli
