// All-or-nothing writes of several outputs (OutputSet.hpp).
#include "io/OutputSet.hpp"

#include "io/TemporaryFiles.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <set>
#include <stdexcept>
#include <sys/stat.h>
#include <system_error>
#include <unistd.h>

namespace semshade::io {
namespace fs = std::filesystem;

namespace {

/// Where a path points, for comparing outputs: absolute, symlinks and ".." resolved as far
/// as the path exists.
fs::path resolved(const fs::path& p) {
    std::error_code ec;
    fs::path r = fs::weakly_canonical(fs::absolute(p, ec), ec);
    return ec ? fs::absolute(p, ec).lexically_normal() : r;
}

/// What identifies an output's file: its resolved path, and device and inode when it exists
/// (another hard link of the same file is the same output).
struct FileIdentity {
    fs::path path;
    dev_t device = 0;
    ino_t inode = 0;
    bool exists = false;

    explicit FileIdentity(const fs::path& p) : path(resolved(p)) {
        struct stat st {};
        if (::stat(p.c_str(), &st) == 0) {
            exists = true;
            device = st.st_dev;
            inode = st.st_ino;
        }
    }
    bool operator==(const FileIdentity& o) const {
        return path == o.path || (exists && o.exists && device == o.device && inode == o.inode);
    }
};

fs::path directoryOf(const fs::path& target) {
    return target.parent_path().empty() ? fs::path(".") : target.parent_path();
}

void syncFile(const fs::path& path, const fs::path& target) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw std::runtime_error(target.string() + ": cannot reopen the written file for fsync");
    const int rc = ::fsync(fd);
    ::close(fd);
    if (rc != 0) throw std::runtime_error(target.string() + ": fsync failed (disk full?)");
}

/// Makes the renames durable; filesystems that cannot sync a directory are no error.
void syncDirectory(const fs::path& dir) {
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;
    ::fsync(fd);
    ::close(fd);
}

/// Why `target` cannot take the rename of `temp` now; empty when it can.
std::string destinationProblem(const fs::path& target, const fs::path& temp) {
    struct stat st {};
    const fs::path dir = directoryOf(target);
    if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
        return "directory " + dir.string() + " does not exist";
    if (::stat(target.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) return "is a directory";
    if (::lstat(temp.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
        return "the written temporary " + temp.filename().string() + " has gone";
    return {};
}

} // namespace

std::string collidingOutputs(const std::vector<NamedOutput>& outputs,
                             const std::vector<NamedOutput>& inputs) {
    const auto message = [](const NamedOutput& a, const NamedOutput& b) {
        return a.path.string() + ": " + a.what + " is the same file as " + b.what +
               (a.path == b.path ? "" : " (" + b.path.string() + ")");
    };
    std::vector<FileIdentity> ids, inputIds;
    for (const NamedOutput& o : outputs)
        ids.emplace_back(o.path);
    for (const NamedOutput& in : inputs)
        inputIds.emplace_back(in.path);
    for (size_t i = 0; i < outputs.size(); ++i) {
        for (size_t j = 0; j < i; ++j)
            if (ids[i] == ids[j]) return message(outputs[i], outputs[j]);
        for (size_t j = 0; j < inputs.size(); ++j)
            if (ids[i] == inputIds[j]) return message(outputs[i], inputs[j]);
    }
    return {};
}

OutputSet::~OutputSet() {
    rollback();
}

void OutputSet::stage(const fs::path& target, const std::function<void(const fs::path&)>& writer) {
    // A safety net under the callers' collidingOutputs(): a second temporary for one target
    // would make commit() replace the first output by the second.
    const fs::path where = resolved(target);
    for (const Staged& s : staged_)
        if (s.resolvedTarget == where)
            throw std::logic_error(target.string() + ": written twice by one command (same file as " +
                                   s.target.string() + ")");
    removeStaleTemporaries(target);
    staged_.reserve(staged_.size() + 1); // push_back below must not throw once the file is written
    Staged s{target, where, temporarySibling(target), -1};
    // Armed before the file exists: a signal during the write must find it.
    s.signalSlot = removeOnSignal(s.temp);
    try {
        writer(s.temp);
        syncFile(s.temp, target);
    } catch (...) {
        ::unlink(s.temp.c_str());
        releaseOnSignal(s.signalSlot);
        throw;
    }
    staged_.push_back(std::move(s));
}

void OutputSet::stageBytes(const fs::path& target, const void* data, size_t bytes) {
    stage(target, [&](const fs::path& temp) {
        FILE* f = std::fopen(temp.c_str(), "wbe");
        if (!f)
            throw std::runtime_error(target.string() + ": cannot open for writing (" + std::strerror(errno) +
                                     ")");
        const size_t written = bytes ? std::fwrite(data, 1, bytes, f) : 0;
        const bool ok = std::fclose(f) == 0 && written == bytes;
        if (!ok) throw std::runtime_error(target.string() + ": write failed (disk full?)");
    });
}

void OutputSet::stageText(const fs::path& target, const std::string& text) {
    stageBytes(target, text.data(), text.size());
}

void OutputSet::commit() {
    for (const Staged& s : staged_)
        if (const std::string problem = destinationProblem(s.target, s.temp); !problem.empty()) {
            const std::string message = s.target.string() + ": " + problem + "; no output written";
            rollback(); // `s` is gone after this
            throw std::runtime_error(message);
        }
    std::set<fs::path> directories;
    for (size_t i = 0; i < staged_.size(); ++i) {
        Staged& s = staged_[i];
        if (::rename(s.temp.c_str(), s.target.c_str()) != 0) {
            const int err = errno;
            std::string written;
            for (size_t j = 0; j < i; ++j)
                written += (j ? ", " : "") + staged_[j].target.string();
            const std::string message =
                s.target.string() + ": cannot replace file: " + std::strerror(err) +
                (written.empty() ? "; no output written" : "; already written: " + written);
            // The renamed ones are outputs now (their slots released); the rest are removed.
            staged_.erase(staged_.begin(), staged_.begin() + long(i));
            rollback(); // `s` is gone after this
            throw std::runtime_error(message);
        }
        // After the rename, not before: a signal in between must still find the temporary.
        releaseOnSignal(s.signalSlot);
        directories.insert(directoryOf(s.target));
    }
    staged_.clear();
    for (const fs::path& dir : directories)
        syncDirectory(dir);
}

void OutputSet::rollback() {
    for (Staged& s : staged_) {
        ::unlink(s.temp.c_str());
        releaseOnSignal(s.signalSlot);
    }
    staged_.clear();
}

const fs::path& OutputSet::temporaryOf(const fs::path& target) const {
    for (const Staged& s : staged_)
        if (s.target == target) return s.temp;
    throw std::logic_error(target.string() + ": not staged");
}

std::vector<fs::path> OutputSet::targets() const {
    std::vector<fs::path> t;
    for (const Staged& s : staged_)
        t.push_back(s.target);
    return t;
}

} // namespace semshade::io
