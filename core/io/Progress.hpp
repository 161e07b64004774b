// Progress of the steps that can take seconds: kernel builds, scene building and packing, LOD
// building, refinement frames, reference tracing. A first render on a new machine spends most
// of a minute in them; without a word on stderr that looks like a hang.
//
// Three styles: on a terminal one line redrawn in place (\r, at most ~10 Hz) with a bar,
// percentage and ETA, whose final form stays once the step ends; elsewhere (a pipe, a log) one
// plain line per step when it ends; quiet prints nothing. In both printing styles a step that
// ends within ProgressOptions::minSeconds prints nothing at all, so a warm run stays silent.
//
// The library prints nothing by itself: whoever wants progress makes a ProgressSink and hands
// it down (cl::Context::setProgress, loadScene, the options structs); a null sink is no
// progress. advance() may be called from worker threads.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace semshade {

enum class ProgressStyle {
    Quiet,    ///< nothing
    Plain,    ///< "semshade: NAME: SUMMARY, 3.2 s" when a step that took >= minSeconds ends
    Terminal, ///< the running step redrawn in place, its final line kept
};

struct ProgressOptions {
    ProgressStyle style = ProgressStyle::Quiet;
    double minSeconds = 1.0;    ///< steps shorter than this print nothing
    double redrawSeconds = 0.1; ///< Terminal: least time between two redraws
    int columns = 0;            ///< Terminal: line width; 0 asks the terminal on stderr (else 80)
    /// Where text goes; default: stderr, flushed after each write.
    std::function<void(std::string_view)> write;
    /// Monotonic seconds; default: std::chrono::steady_clock.
    std::function<double()> clock;
    /// Terminal: a thread redraws while a step runs, so steps that never advance (a kernel
    /// build is one blocking call) still show their elapsed time. Tests turn it off and poll().
    bool redrawThread = true;
};

class ProgressSink;

/// One running step. Default-constructed (or from a null sink) it does nothing.
class ProgressStep {
  public:
    ProgressStep() = default;
    ProgressStep(ProgressStep&& other) noexcept;
    ProgressStep& operator=(ProgressStep&& other) noexcept;
    ProgressStep(const ProgressStep&) = delete;
    ProgressStep& operator=(const ProgressStep&) = delete;
    /// Ends the step as done() would; while an exception unwinds it ends without a line, so
    /// the error message is the last thing printed.
    ~ProgressStep();

    void advance(uint64_t n = 1); ///< thread-safe
    void set(uint64_t done);      ///< thread-safe: the count of units done so far
    void setTotal(uint64_t total);
    /// Ends the step; `summary` replaces "DONE UNIT" in the final line ("1,234 molecules").
    void done(const std::string& summary = {});
    bool active() const { return state_ != nullptr; }

  private:
    friend class ProgressSink;
    struct State;
    ProgressStep(ProgressSink* sink, std::shared_ptr<State> state) : sink_(sink), state_(std::move(state)) {}
    ProgressSink* sink_ = nullptr;
    std::shared_ptr<State> state_;
};

class ProgressSink {
  public:
    explicit ProgressSink(ProgressOptions options = {});
    ~ProgressSink();
    ProgressSink(const ProgressSink&) = delete;
    ProgressSink& operator=(const ProgressSink&) = delete;

    /// Quiet when asked, Terminal when `fd` is a terminal, else Plain.
    static ProgressStyle styleFor(bool quiet, int fd = 2);

    /// Starts a step; `total` 0 means unknown (the line shows the elapsed time instead).
    /// Steps may nest: the innermost one that has run minSeconds is the one drawn.
    ProgressStep step(std::string name, uint64_t total = 0, std::string unit = {});
    /// Terminal: redraws the line if a step is due (the redraw thread calls it; tests do).
    void poll();
    ProgressStyle style() const { return options_.style; }

  private:
    friend class ProgressStep;
    void end(const std::shared_ptr<ProgressStep::State>& state, const std::string& summary, bool silently);
    void drawLocked(double now);
    void clearLocked();
    void redrawLoop();

    ProgressOptions options_;
    std::mutex mutex_;
    std::vector<std::shared_ptr<ProgressStep::State>> active_;
    double lastDraw_ = -1e300;
    bool lineShown_ = false;
    std::condition_variable wake_;
    bool stopping_ = false;
    std::thread redraw_;
};

/// sink ? sink->step(...) : an inactive step. What library code calls.
ProgressStep startStep(ProgressSink* sink, std::string name, uint64_t total = 0, std::string unit = {});

// The text of the lines, apart so tests check the arithmetic.

/// 1234567 → "1,234,567".
std::string formatCount(uint64_t n);
/// Durations: "0.4 s", "12 s", "2 min 05 s", "1 h 02 min".
std::string formatSeconds(double seconds);
/// Seconds left from the rate so far; negative when unknown (nothing done, or no total).
double etaSeconds(uint64_t done, uint64_t total, double elapsed);
/// The running line: "semshade: NAME [#####.....]  45%  450/1,000 UNIT  ETA 12 s", or
/// "semshade: NAME ... 4.2 s" without a total; at most `columns` − 1 characters.
std::string runningLine(const std::string& name, uint64_t done, uint64_t total, const std::string& unit,
                        double elapsed, int columns);
/// The final line: "semshade: NAME: SUMMARY, 3.2 s" (SUMMARY defaults to "DONE UNIT" when the
/// step counted anything, else it is left out).
std::string finalLine(const std::string& name, uint64_t done, const std::string& unit,
                      const std::string& summary, double elapsed);

} // namespace semshade
