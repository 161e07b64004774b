#include "io/Progress.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <sys/ioctl.h>
#include <unistd.h>
#include <utility>

namespace semshade {

struct ProgressStep::State {
    std::string name, unit;
    std::atomic<uint64_t> done{0}, total{0};
    double start = 0.0;
    bool ended = false; // guarded by the sink's mutex
};

namespace {

double steadySeconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void writeStderr(std::string_view text) {
    std::fwrite(text.data(), 1, text.size(), stderr);
    std::fflush(stderr);
}

int terminalColumns() {
    winsize w{};
    if (ioctl(STDERR_FILENO, TIOCGWINSZ, &w) == 0 && w.ws_col > 0) return w.ws_col;
    return 80;
}

} // namespace

std::string formatCount(uint64_t n) {
    std::string digits = std::to_string(n), out;
    for (size_t i = 0; i < digits.size(); ++i) {
        if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
        out += digits[i];
    }
    return out;
}

std::string formatSeconds(double s) {
    char text[48];
    s = std::max(s, 0.0);
    if (s < 9.95) {
        std::snprintf(text, sizeof text, "%.1f s", s);
    } else if (s < 59.5) {
        std::snprintf(text, sizeof text, "%.0f s", s);
    } else if (s < 3599.5) {
        const long total = std::lround(s);
        std::snprintf(text, sizeof text, "%ld min %02ld s", total / 60, total % 60);
    } else {
        const long minutes = std::lround(s / 60.0);
        std::snprintf(text, sizeof text, "%ld h %02ld min", minutes / 60, minutes % 60);
    }
    return text;
}

double etaSeconds(uint64_t done, uint64_t total, double elapsed) {
    if (total == 0 || done == 0 || elapsed <= 0.0) return -1.0;
    if (done >= total) return 0.0;
    return elapsed * double(total - done) / double(done);
}

std::string runningLine(const std::string& name, uint64_t done, uint64_t total, const std::string& unit,
                        double elapsed, int columns) {
    std::string line = "semshade: " + name;
    if (total == 0) {
        line += " ... " + formatSeconds(elapsed);
        if (done > 0) line += "  " + formatCount(done) + (unit.empty() ? "" : " " + unit);
    } else {
        const double fraction = std::min(1.0, double(done) / double(total));
        constexpr int kBar = 20;
        const int filled = int(fraction * kBar);
        char percent[16];
        std::snprintf(percent, sizeof percent, "%3d%%", int(fraction * 100.0));
        line += " [" + std::string(size_t(filled), '#') + std::string(size_t(kBar - filled), '.') + "] " +
                percent + "  " + formatCount(std::min(done, total)) + "/" + formatCount(total) +
                (unit.empty() ? "" : " " + unit);
        const double eta = etaSeconds(done, total, elapsed);
        if (eta >= 0.0) line += "  ETA " + formatSeconds(eta);
    }
    // A line wider than the terminal wraps, and \r then only returns to its last row.
    if (columns > 1 && line.size() > size_t(columns - 1)) line.resize(size_t(columns - 1));
    return line;
}

std::string finalLine(const std::string& name, uint64_t done, const std::string& unit,
                      const std::string& summary, double elapsed) {
    std::string what = summary;
    if (what.empty() && done > 0) what = formatCount(done) + (unit.empty() ? "" : " " + unit);
    return "semshade: " + name + ": " + (what.empty() ? "" : what + ", ") + formatSeconds(elapsed);
}

// ---- ProgressStep ----

ProgressStep::ProgressStep(ProgressStep&& other) noexcept
    : sink_(std::exchange(other.sink_, nullptr)), state_(std::move(other.state_)) {}

ProgressStep& ProgressStep::operator=(ProgressStep&& other) noexcept {
    if (this != &other) {
        done();
        sink_ = std::exchange(other.sink_, nullptr);
        state_ = std::move(other.state_);
    }
    return *this;
}

ProgressStep::~ProgressStep() {
    if (!state_) return;
    try {
        sink_->end(state_, {}, std::uncaught_exceptions() > 0);
    } catch (...) {
        // Progress output never turns into an error of its own.
    }
}

void ProgressStep::advance(uint64_t n) {
    if (state_) state_->done.fetch_add(n, std::memory_order_relaxed);
}

void ProgressStep::set(uint64_t done) {
    if (state_) state_->done.store(done, std::memory_order_relaxed);
}

void ProgressStep::setTotal(uint64_t total) {
    if (state_) state_->total.store(total, std::memory_order_relaxed);
}

void ProgressStep::done(const std::string& summary) {
    if (!state_) return;
    sink_->end(state_, summary, false);
    state_.reset();
    sink_ = nullptr;
}

// ---- ProgressSink ----

ProgressSink::ProgressSink(ProgressOptions options) : options_(std::move(options)) {
    if (!options_.write) options_.write = writeStderr;
    if (!options_.clock) options_.clock = steadySeconds;
    if (options_.columns <= 0)
        options_.columns = options_.style == ProgressStyle::Terminal ? terminalColumns() : 80;
}

ProgressSink::~ProgressSink() {
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
    }
    wake_.notify_all();
    if (redraw_.joinable()) redraw_.join();
    std::lock_guard lock(mutex_);
    clearLocked();
}

ProgressStyle ProgressSink::styleFor(bool quiet, int fd) {
    if (quiet) return ProgressStyle::Quiet;
    return isatty(fd) ? ProgressStyle::Terminal : ProgressStyle::Plain;
}

ProgressStep ProgressSink::step(std::string name, uint64_t total, std::string unit) {
    if (options_.style == ProgressStyle::Quiet) return ProgressStep();
    auto state = std::make_shared<ProgressStep::State>();
    state->name = std::move(name);
    state->unit = std::move(unit);
    state->total = total;
    state->start = options_.clock();
    std::lock_guard lock(mutex_);
    active_.push_back(state);
    if (options_.style == ProgressStyle::Terminal && options_.redrawThread && !redraw_.joinable())
        redraw_ = std::thread([this] { redrawLoop(); });
    return ProgressStep(this, std::move(state));
}

void ProgressSink::poll() {
    if (options_.style != ProgressStyle::Terminal) return;
    std::lock_guard lock(mutex_);
    const double now = options_.clock();
    if (now - lastDraw_ < options_.redrawSeconds - 1e-9) return; // ~10 Hz: a terminal is not a log
    drawLocked(now);
}

void ProgressSink::drawLocked(double now) {
    // The innermost step that has run long enough; younger inner steps leave the outer one shown.
    for (auto it = active_.rbegin(); it != active_.rend(); ++it) {
        const ProgressStep::State& s = **it;
        const double elapsed = now - s.start;
        if (elapsed < options_.minSeconds) continue;
        const std::string line =
            runningLine(s.name, s.done.load(std::memory_order_relaxed),
                        s.total.load(std::memory_order_relaxed), s.unit, elapsed, options_.columns);
        options_.write("\r\033[K" + line);
        lineShown_ = true;
        lastDraw_ = now;
        return;
    }
}

void ProgressSink::clearLocked() {
    if (!lineShown_) return;
    options_.write("\r\033[K");
    lineShown_ = false;
}

void ProgressSink::end(const std::shared_ptr<ProgressStep::State>& state, const std::string& summary,
                       bool silently) {
    std::lock_guard lock(mutex_);
    if (state->ended) return;
    state->ended = true;
    active_.erase(std::remove(active_.begin(), active_.end(), state), active_.end());
    const double elapsed = options_.clock() - state->start;
    const bool report = !silently && elapsed >= options_.minSeconds;
    if (options_.style == ProgressStyle::Terminal) {
        if (!report && !silently) return; // a short step: whatever line is shown stays
        clearLocked();
        lastDraw_ = -1e300; // an outer step still running is redrawn at the next poll
    }
    if (report)
        options_.write(finalLine(state->name, state->done.load(), state->unit, summary, elapsed) + "\n");
}

void ProgressSink::redrawLoop() {
    std::unique_lock lock(mutex_);
    while (!stopping_) {
        wake_.wait_for(lock, std::chrono::duration<double>(options_.redrawSeconds));
        if (stopping_) break;
        const double now = options_.clock();
        if (now - lastDraw_ >= options_.redrawSeconds * 0.5) drawLocked(now);
    }
}

ProgressStep startStep(ProgressSink* sink, std::string name, uint64_t total, std::string unit) {
    return sink ? sink->step(std::move(name), total, std::move(unit)) : ProgressStep();
}

} // namespace semshade
