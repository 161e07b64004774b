// Atomic writes of one file (AtomicFile.hpp): an OutputSet of one output.
#include "io/AtomicFile.hpp"

#include "io/OutputSet.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <system_error>
#include <unistd.h>

namespace semshade::io {
namespace fs = std::filesystem;

void writeFileAtomically(const fs::path& target, const void* data, size_t bytes) {
    OutputSet one;
    one.stageBytes(target, data, bytes);
    one.commit();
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
    const int slot = removeOnSignal(probe);
    const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    if (fd < 0) {
        const int err = errno;
        releaseOnSignal(slot);
        throw std::runtime_error(target.string() + ": directory " + dir.string() + " is not writable (" +
                                 std::strerror(err) + ")");
    }
    ::close(fd);
    ::unlink(probe.c_str());
    releaseOnSignal(slot);
}

} // namespace semshade::io
