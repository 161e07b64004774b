// The temporary files that atomic writes (AtomicFile.hpp, OutputSet.hpp) leave next to their
// targets while they write: how they are named, how they are removed when the process is
// interrupted (SIGINT, SIGTERM, SIGHUP), and how the leftovers of a killed process (SIGKILL,
// a crash, a power cut) are recognised and removed by the next write to the same target.
//
// A temporary of target DIR/STEM.EXT is DIR/.STEM.tmpPID-N.EXT: hidden, in the target's
// directory (same filesystem, so rename is atomic), with the writer's PID, a per-process
// counter N and the target's extension (extension-driven writers such as OIIO pick the format).
#pragma once

#include <chrono>
#include <filesystem>
#include <optional>
#include <sys/types.h>

namespace semshade::io {

/// A fresh temporary name for `target` (unique within this process: the counter).
std::filesystem::path temporarySibling(const std::filesystem::path& target);

/// The writer's PID when `candidate` (a file name, no directory) is a temporary sibling of
/// `target`'s name: exactly ".STEM.tmp<digits>-<digits>EXT"; nothing otherwise.
std::optional<pid_t> temporaryWriterPid(const std::filesystem::path& target,
                                        const std::filesystem::path& candidate);

/// Temporaries older than this are stale whoever wrote them: what the PID cannot tell (a
/// writer on another host or in another PID namespace sharing the directory) gets a day.
inline constexpr std::chrono::hours kStaleTemporaryAge{24};

/// Whether the temporary `temp`, written by process `pid`, is a leftover nobody will finish:
/// never when `pid` is this process; yes when no process `pid` exists, when process `pid`
/// started after `temp` was last modified (the PID was reused: that process cannot have
/// written it), or when `temp` is older than `maxAge`. A live writer keeps its temporary.
bool isStaleTemporary(const std::filesystem::path& temp, pid_t pid,
                      std::chrono::seconds maxAge = kStaleTemporaryAge);

/// Removes the stale temporaries of `target` (same directory, same name); returns how many.
/// Never throws: cleaning up is a courtesy, not part of the write.
int removeStaleTemporaries(const std::filesystem::path& target);

/// Registers `temp` to be unlinked if the process gets SIGINT, SIGTERM or SIGHUP before
/// releaseOnSignal(slot); installs the handler on first use. A signal the process ignores (as
/// under nohup) stays ignored. A handler someone else installed first (PoCL installs one for
/// each of the three when its first OpenCL context is made) is chained: ours unlinks every
/// registered path, puts the previous action back and re-raises, so the previous handler, or the
/// default action, runs as if ours were not there and the exit status still says "killed by
/// signal". Handlers installed after ours chain to ours the same way (PoCL does). Returns the
/// slot, or -1 when the table (1024 paths) is full or the path too long: that temporary is then
/// left to removeStaleTemporaries.
int removeOnSignal(const std::filesystem::path& temp);
/// Forgets a slot of removeOnSignal (-1 is ignored). Call after the temporary is renamed or removed.
void releaseOnSignal(int slot);

} // namespace semshade::io
