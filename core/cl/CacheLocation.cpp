#include "cl/CacheLocation.hpp"

#include <cstdlib>
#include <mutex>
#include <system_error>

namespace semshade::cl {

std::filesystem::path buildTreeOfExecutable() {
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec || exe.empty()) return {};
    const std::filesystem::path bin = exe.parent_path();
    if (bin.filename() != "bin") return {};
    const std::filesystem::path tree = bin.parent_path();
    if (!std::filesystem::is_regular_file(tree / "CMakeCache.txt", ec)) return {};
    return tree;
}

std::filesystem::path defaultProgramCacheDirectory() {
    if (const char* d = std::getenv("SEMSHADE_CACHE_DIR"); d && *d) return d;
    if (const auto tree = buildTreeOfExecutable(); !tree.empty()) return tree / "kernel-cache";
    if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::filesystem::path(x) / "semshade";
    if (const char* h = std::getenv("HOME"); h && *h) return std::filesystem::path(h) / ".cache" / "semshade";
    return {};
}

void preparePoclCacheDirectory() {
    static std::once_flag once;
    std::call_once(once, [] {
        if (const char* d = std::getenv("POCL_CACHE_DIR"); d && *d) return;
        const auto tree = buildTreeOfExecutable();
        if (tree.empty()) return;
        const std::filesystem::path dir = tree / "pocl-cache";
        std::error_code ec;
        std::filesystem::create_directories(dir, ec);
        if (!ec) setenv("POCL_CACHE_DIR", dir.c_str(), 0);
    });
}

} // namespace semshade::cl
