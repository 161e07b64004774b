// Atomic file writes (AtomicFile.hpp): temporary file, fsync, rename.
#include "io/AtomicFile.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace semshade::io {
namespace fs = std::filesystem;

fs::path temporarySibling(const fs::path& target) {
    static std::atomic<unsigned> counter{0};
    // Built by append: GCC 12 warns falsely (-Wrestrict) on `"." + std::string` here.
    std::string name(1, '.');
    name += target.stem().string();
    name += ".tmp";
    name += std::to_string(::getpid());
    name += '-';
    name += std::to_string(counter++);
    name += target.extension().string();
    fs::path t = target;
    t.replace_filename(name);
    return t;
}

namespace {
void syncFile(const fs::path& path) {
    const int fd = ::open(path.c_str(), O_RDONLY);
    if (fd < 0) throw std::runtime_error(path.string() + ": cannot reopen for fsync");
    const int rc = ::fsync(fd);
    ::close(fd);
    if (rc != 0) throw std::runtime_error(path.string() + ": fsync failed");
}
} // namespace

void replaceFileAtomically(const fs::path& target, const std::function<void(const fs::path&)>& writer) {
    const fs::path temp = temporarySibling(target);
    try {
        writer(temp);
        syncFile(temp);
        std::error_code ec;
        fs::rename(temp, target, ec);
        if (ec) throw std::runtime_error(target.string() + ": cannot replace file: " + ec.message());
    } catch (...) {
        std::error_code ignored;
        fs::remove(temp, ignored);
        throw;
    }
}

void writeFileAtomically(const fs::path& target, const void* data, size_t bytes) {
    replaceFileAtomically(target, [&](const fs::path& temp) {
        FILE* f = std::fopen(temp.c_str(), "wb");
        if (!f) throw std::runtime_error(target.string() + ": cannot open for writing");
        const size_t written = bytes ? std::fwrite(data, 1, bytes, f) : 0;
        const bool ok = std::fclose(f) == 0 && written == bytes;
        if (!ok) throw std::runtime_error(target.string() + ": write failed (disk full?)");
    });
}

void writeFileAtomically(const fs::path& target, const std::string& text) {
    writeFileAtomically(target, text.data(), text.size());
}

void checkWritableTarget(const fs::path& target) {
    const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        throw std::runtime_error(target.string() + ": directory " + dir.string() + " does not exist");
    if (fs::is_directory(target, ec)) throw std::runtime_error(target.string() + ": is a directory");
    // Probe by creating (and removing) the temporary sibling the writer will use: access(W_OK)
    // says yes to root on read-only or special filesystems where creating a file still fails.
    const fs::path probe = temporarySibling(target);
    const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    if (fd < 0) {
        const int err = errno;
        throw std::runtime_error(target.string() + ": directory " + dir.string() + " is not writable (" +
                                 std::strerror(err) + ")");
    }
    ::close(fd);
    ::unlink(probe.c_str());
}

} // namespace semshade::io
