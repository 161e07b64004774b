// Where kernel binaries are cached (core/cl/CacheLocation.hpp): this test binary runs from
// <build>/bin, so it finds its build tree, and with no SEMSHADE_CACHE_DIR its programs go to
// <build>/kernel-cache, the directory the build's warm-kernels step fills.
#include "cl/CacheLocation.hpp"

#include <cstdlib>
#include <gtest/gtest.h>
#include <optional>
#include <string>

namespace semshade {
namespace {

// Sets or unsets an environment variable for one scope, then restores it.
class ScopedEnv {
  public:
    ScopedEnv(const char* name, const char* value) : name_(name) {
        if (const char* old = std::getenv(name)) old_ = old;
        if (value)
            setenv(name, value, 1);
        else
            unsetenv(name);
    }
    ~ScopedEnv() {
        if (old_)
            setenv(name_, old_->c_str(), 1);
        else
            unsetenv(name_);
    }

  private:
    const char* name_;
    std::optional<std::string> old_;
};

TEST(CacheLocation, TheTestBinaryKnowsItsBuildTree) {
    EXPECT_EQ(std::filesystem::weakly_canonical(cl::buildTreeOfExecutable()),
              std::filesystem::weakly_canonical(SEMSHADE_BINARY_DIR));
}

TEST(CacheLocation, BuildTreeCacheUnlessTheEnvironmentNamesOne) {
    {
        ScopedEnv unset("SEMSHADE_CACHE_DIR", nullptr);
        ScopedEnv xdg("XDG_CACHE_HOME", "/nonexistent/xdg"); // the build tree comes first
        EXPECT_EQ(
            std::filesystem::weakly_canonical(cl::defaultProgramCacheDirectory()),
            std::filesystem::weakly_canonical(std::filesystem::path(SEMSHADE_BINARY_DIR) / "kernel-cache"));
    }
    ScopedEnv set("SEMSHADE_CACHE_DIR", "/tmp/elsewhere");
    EXPECT_EQ(cl::defaultProgramCacheDirectory(), std::filesystem::path("/tmp/elsewhere"));
}

} // namespace
} // namespace semshade
