// All of a command's outputs, or none: every output is first written to a temporary sibling
// (TemporaryFiles.hpp), and only commit() renames them onto their targets, one after another,
// once all are written. An exception, a return without commit() or SIGINT/SIGTERM/SIGHUP
// removes the temporaries and leaves every target as it was.
//
// The window that remains: commit() checks every destination before the first rename (the
// directory exists, the target is no directory, the temporary is still there), so a rename
// fails midway only when something changes the filesystem between that check and the rename
// (another process replacing a target by a directory, removing a directory, an I/O error).
// Then the outputs renamed before it stay renamed, the others are removed, and commit() throws
// naming the one that failed. A signal that lands inside the rename loop itself (microseconds;
// another thread may take it, so blocking it here would not help) likewise leaves the outputs
// renamed so far. rename(2) itself never leaves a target half-written.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace semshade::io {

/// One output of a command, named by what asked for it ("--out", "--aov depth", "--map").
struct NamedOutput {
    std::string what;
    std::filesystem::path path;
};

/// "PATH2: WHAT2 is the same file as WHAT1 (PATH1)" for the first two outputs naming one file
/// (same path after resolving symlinks and "..", or the same existing file by another name),
/// or for the first output that is one of `inputs` (the files the command reads, which may
/// repeat among themselves); empty when all are distinct. Callers report it as a usage error
/// before any work.
std::string collidingOutputs(const std::vector<NamedOutput>& outputs,
                             const std::vector<NamedOutput>& inputs = {});

class OutputSet {
  public:
    OutputSet() = default;
    OutputSet(const OutputSet&) = delete;
    OutputSet& operator=(const OutputSet&) = delete;
    /// Removes the temporaries of an uncommitted set.
    ~OutputSet();

    /// Writes one output now: removes stale temporaries of `target` (TemporaryFiles.hpp),
    /// calls `writer(tempPath)`, fsyncs the result and keeps it for commit(). `target` itself
    /// is untouched. Throws (the temporary removed) when the writer throws, the temporary
    /// cannot be synced, or `target` was staged already in this set.
    void stage(const std::filesystem::path& target,
               const std::function<void(const std::filesystem::path&)>& writer);
    /// stage() of bytes / text written with stdio.
    void stageBytes(const std::filesystem::path& target, const void* data, size_t bytes);
    void stageText(const std::filesystem::path& target, const std::string& text);

    /// Checks every destination, then renames every temporary onto its target in staging order
    /// and syncs their directories. Throws naming the target when a check or a rename fails
    /// (see the window above); the set is empty afterwards either way.
    void commit();
    /// Removes every temporary now; targets stay as they were.
    void rollback();

    /// The temporary that holds `target` until commit() (for a tool that reads one staged
    /// output to make another); throws std::logic_error when `target` is not staged.
    const std::filesystem::path& temporaryOf(const std::filesystem::path& target) const;
    /// The staged targets, in staging order.
    std::vector<std::filesystem::path> targets() const;
    bool empty() const { return staged_.empty(); }

  private:
    struct Staged {
        std::filesystem::path target, resolvedTarget, temp;
        int signalSlot = -1; ///< removeOnSignal's slot
    };
    std::vector<Staged> staged_;
};

} // namespace semshade::io
