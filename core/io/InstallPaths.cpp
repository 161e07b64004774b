#include "io/InstallPaths.hpp"

#include <cstdlib>
#include <system_error>

namespace semshade {

std::filesystem::path executableDir() {
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec || exe.empty()) return std::filesystem::current_path(ec);
    return exe.parent_path();
}

std::filesystem::path dataDir() {
    return (executableDir().parent_path() / "share" / "semshade").lexically_normal();
}

std::filesystem::path userDataDir() {
    // XDG Base Directory: a relative XDG_DATA_HOME is invalid and must be ignored.
    if (const char* x = std::getenv("XDG_DATA_HOME"); x && *x == '/')
        return std::filesystem::path(x) / "semshade";
    if (const char* h = std::getenv("HOME"); h && *h)
        return std::filesystem::path(h) / ".local" / "share" / "semshade";
    return std::filesystem::temp_directory_path() / "semshade-data";
}

} // namespace semshade
