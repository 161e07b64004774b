// Temporary siblings of atomic writes (TemporaryFiles.hpp): names, removal on SIGINT/SIGTERM/
// SIGHUP, and recognising the stale ones a killed process left.
#include "io/TemporaryFiles.hpp"

#include <array>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <limits>
#include <mutex>
#include <signal.h>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <system_error>
#include <unistd.h>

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
bool allDigits(std::string_view s) {
    if (s.empty()) return false;
    for (char c : s)
        if (c < '0' || c > '9') return false;
    return true;
}
} // namespace

std::optional<pid_t> temporaryWriterPid(const fs::path& target, const fs::path& candidate) {
    const std::string prefix = "." + target.stem().string() + ".tmp";
    const std::string suffix = target.extension().string();
    const std::string name = candidate.filename().string();
    if (name.size() < prefix.size() + suffix.size() + 3) return std::nullopt; // "P-N" at least
    if (name.compare(0, prefix.size(), prefix) != 0) return std::nullopt;
    if (name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) return std::nullopt;
    const std::string_view middle(name.data() + prefix.size(), name.size() - prefix.size() - suffix.size());
    const size_t dash = middle.find('-');
    if (dash == std::string_view::npos) return std::nullopt;
    const std::string_view pidText = middle.substr(0, dash), counterText = middle.substr(dash + 1);
    if (!allDigits(pidText) || !allDigits(counterText)) return std::nullopt;
    long long pid = 0;
    const auto [end, ec] = std::from_chars(pidText.data(), pidText.data() + pidText.size(), pid);
    if (ec != std::errc() || end != pidText.data() + pidText.size() || pid <= 0 || pid > INT_MAX)
        return std::nullopt;
    return pid_t(pid);
}

namespace {

/// When process `pid` started, in seconds since the epoch, from /proc (Linux); nothing when
/// /proc cannot say. Field 22 of /proc/PID/stat is the start in clock ticks after boot; the
/// command name (field 2) is in parentheses and may itself hold spaces and parentheses.
std::optional<double> processStartTime(pid_t pid) {
    std::ifstream statFile("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    if (!std::getline(statFile, line)) return std::nullopt;
    const size_t close = line.rfind(')');
    if (close == std::string::npos) return std::nullopt;
    std::istringstream fields(line.substr(close + 1));
    std::string field;
    for (int i = 3; i <= 22; ++i)
        if (!(fields >> field)) return std::nullopt;
    std::ifstream procStat("/proc/stat");
    long long bootTime = -1;
    for (std::string key; procStat >> key;) {
        if (key == "btime") {
            procStat >> bootTime;
            break;
        }
        procStat.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
    }
    const long ticksPerSecond = ::sysconf(_SC_CLK_TCK);
    if (bootTime < 0 || ticksPerSecond <= 0) return std::nullopt;
    try {
        return double(bootTime) + std::stod(field) / double(ticksPerSecond);
    } catch (const std::exception&) {
        return std::nullopt;
    }
}

} // namespace

bool isStaleTemporary(const fs::path& temp, pid_t pid, std::chrono::seconds maxAge) {
    if (pid <= 0 || pid == ::getpid()) return false;
    struct stat st {};
    if (::lstat(temp.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return false; // gone, or no file of ours
    const double modified = double(st.st_mtim.tv_sec) + 1e-9 * double(st.st_mtim.tv_nsec);
    const double now =
        std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    if (now - modified > double(maxAge.count())) return true;
    if (::kill(pid, 0) != 0 && errno == ESRCH) return true;
    // The PID lives, but perhaps as another process: one that started after the temporary's
    // last write cannot be its writer. 2 s of slack: /proc's boot time is whole seconds.
    const auto started = processStartTime(pid);
    return started && *started > modified + 2.0;
}

int removeStaleTemporaries(const fs::path& target) {
    const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
    std::error_code ec;
    fs::directory_iterator it(dir, ec), end;
    int removed = 0;
    for (; !ec && it != end; it.increment(ec)) {
        const fs::path& candidate = it->path();
        const auto pid = temporaryWriterPid(target, candidate.filename());
        if (pid && isStaleTemporary(candidate, *pid) && ::unlink(candidate.c_str()) == 0) ++removed;
    }
    return removed;
}

namespace {

// The signal handler may only touch what is async-signal-safe: a fixed table of C strings,
// each published by an atomic state, and unlink(2). Paths are copied in before the slot is
// armed, so the handler never sees a half-written path.
constexpr int kSlots = 1024;
enum SlotState : int { kFree = 0, kFilling = 1, kArmed = 2 };
struct Slot {
    std::atomic<int> state{kFree};
    char path[PATH_MAX];
};
Slot g_slots[kSlots];
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs lock-free atomics");
constexpr std::array kCleanupSignals{SIGINT, SIGTERM, SIGHUP};

// The action each signal had before ours, put back by the handler before it re-raises: the
// default action, or a handler installed before ours (see removeOnSignal).
struct sigaction g_previous[kCleanupSignals.size()];

extern "C" void removeTemporariesThenDie(int sig) {
    const int savedErrno = errno;
    for (Slot& s : g_slots)
        if (s.state.load(std::memory_order_acquire) == kArmed) ::unlink(s.path);
    for (size_t i = 0; i < kCleanupSignals.size(); ++i)
        if (kCleanupSignals[i] == sig) ::sigaction(sig, &g_previous[i], nullptr);
    errno = savedErrno;
    // `sig` is blocked while this handler runs: the re-raised signal is delivered to the previous
    // action (termination, or the handler we chained) as this handler returns.
    ::raise(sig);
}

void installHandlers() {
    for (size_t i = 0; i < kCleanupSignals.size(); ++i) {
        const int sig = kCleanupSignals[i];
        struct sigaction old {};
        if (::sigaction(sig, nullptr, &old) != 0) continue;
        // Ignored (nohup, background jobs of a shell without job control) stays ignored.
        if (!(old.sa_flags & SA_SIGINFO) && old.sa_handler == SIG_IGN) continue;
        g_previous[i] = old;
        struct sigaction sa {};
        sa.sa_handler = removeTemporariesThenDie;
        sigemptyset(&sa.sa_mask);
        for (int other : kCleanupSignals)
            sigaddset(&sa.sa_mask, other);
        ::sigaction(sig, &sa, nullptr);
    }
}

} // namespace

int removeOnSignal(const fs::path& temp) {
    static std::once_flag installed;
    std::call_once(installed, installHandlers);
    const std::string& text = temp.native();
    if (text.size() + 1 > PATH_MAX) return -1;
    for (int i = 0; i < kSlots; ++i) {
        int expected = kFree;
        if (!g_slots[i].state.compare_exchange_strong(expected, kFilling, std::memory_order_acquire))
            continue;
        std::memcpy(g_slots[i].path, text.c_str(), text.size() + 1);
        g_slots[i].state.store(kArmed, std::memory_order_release);
        return i;
    }
    return -1;
}

void releaseOnSignal(int slot) {
    if (slot >= 0 && slot < kSlots) g_slots[slot].state.store(kFree, std::memory_order_release);
}

} // namespace semshade::io
