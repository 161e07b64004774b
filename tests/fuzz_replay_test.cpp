// Replays the fuzz corpora kept in tests/data/fuzz/<target>/ (minimised corpus plus every input
// that once crashed, hung or tripped a sanitizer, named crash-*, timeout-*, leak-* or oom-*)
// through the same entry points the libFuzzer targets call (tests/fuzz/LoaderFuzz.hpp): each
// file must load or fail with one std::invalid_argument line naming the input (a wrong success
// of the image target, NaN clutter or an ignored decoder error, is a std::logic_error and
// fails); a crash fails the whole test binary.
#include "LoaderFuzz.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <iterator>

namespace semshade {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> corpus(const std::string& name) {
    const fs::path dir = fs::path(SEMSHADE_SOURCE_DIR) / "tests" / "data" / "fuzz" / name;
    std::vector<fs::path> files;
    if (fs::is_directory(dir))
        for (const auto& e : fs::directory_iterator(dir))
            if (e.is_regular_file()) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    return files;
}

TEST(FuzzReplay, EveryKeptInputLoadsOrFailsWithOneLine) {
    for (const auto& [target, name] : fuzz::targets()) {
        const std::vector<fs::path> files = corpus(name);
        EXPECT_GE(files.size(), 5u) << "tests/data/fuzz/" << name << " holds too small a corpus";
        size_t loaded = 0, refused = 0;
        for (const fs::path& f : files) {
            SCOPED_TRACE(f.string());
            std::ifstream in(f, std::ios::binary);
            const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
            std::optional<std::string> error;
            try {
                error = fuzz::load(target, reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
            } catch (const std::exception& e) {
                ADD_FAILURE() << "not an invalid_argument: " << e.what();
                continue;
            }
            if (!error) {
                ++loaded;
                continue;
            }
            ++refused;
            EXPECT_EQ(fuzz::messageProblem(target, *error), "") << *error;
        }
        std::cout << "[ fuzz ] " << name << ": " << files.size() << " inputs, " << loaded << " load, "
                  << refused << " refused with one line\n";
    }
}

} // namespace
} // namespace semshade
