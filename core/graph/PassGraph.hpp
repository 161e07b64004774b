// A per-frame pass graph in the manner of Filament's FrameGraph: passes declare the
// resources they read and write; the requested outputs pin their producers, and every pass
// whose outputs nothing needed reads is culled, with the reason recorded for --stats.
// Parameters that make an effect a no-op are expressed by the renderer as missing read
// edges (composite does not read a disabled effect), so the producer is culled here.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace semshade {

class PassGraph {
  public:
    struct Pass {
        std::string name;
        std::vector<std::string> reads, writes;
        std::function<void()> run;
        std::string idleReason; ///< why its effect is off (empty: "no requested output reads it")
    };
    struct Culled {
        std::string pass, reason;
    };
    struct Result {
        std::vector<std::string> ran;
        std::vector<std::string> produced; ///< resources written by the passes that ran
        std::vector<Culled> culled;
    };

    /// Passes must be added producers first (declaration order is execution order).
    void add(Pass pass) { passes_.push_back(std::move(pass)); }
    /// Runs every pass needed for `requested` resources, in order.
    Result execute(const std::vector<std::string>& requested);
    /// The passes execute() would run, without running them.
    std::vector<std::string> plan(const std::vector<std::string>& requested) const;

  private:
    std::vector<bool> needed(const std::vector<std::string>& requested) const;
    std::vector<Pass> passes_;
};

} // namespace semshade
