// Pass-graph culling (PassGraph.hpp): a reverse walk keeps the passes whose outputs something needed reads.
#include "graph/PassGraph.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

namespace semshade {

std::vector<bool> PassGraph::needed(const std::vector<std::string>& requested) const {
    std::set<std::string> wanted(requested.begin(), requested.end());
    std::set<std::string> produced;
    for (const auto& p : passes_) produced.insert(p.writes.begin(), p.writes.end());
    for (const auto& r : requested)
        if (!produced.count(r)) throw std::logic_error("pass graph: nothing produces '" + r + "'");
    std::vector<bool> keep(passes_.size(), false);
    // Reverse walk: a pass is needed if it writes something a needed consumer (or the
    // request) reads; reference counting over a DAG given in topological order.
    for (size_t i = passes_.size(); i-- > 0;) {
        const Pass& p = passes_[i];
        const bool useful = std::any_of(p.writes.begin(), p.writes.end(), [&](const auto& w) { return wanted.count(w); });
        if (!useful) continue;
        keep[i] = true;
        wanted.insert(p.reads.begin(), p.reads.end());
    }
    return keep;
}

std::vector<std::string> PassGraph::plan(const std::vector<std::string>& requested) const {
    const auto keep = needed(requested);
    std::vector<std::string> names;
    for (size_t i = 0; i < passes_.size(); ++i)
        if (keep[i]) names.push_back(passes_[i].name);
    return names;
}

PassGraph::Result PassGraph::execute(const std::vector<std::string>& requested) {
    const auto keep = needed(requested);
    Result r;
    for (size_t i = 0; i < passes_.size(); ++i) {
        if (keep[i]) {
            passes_[i].run();
            r.ran.push_back(passes_[i].name);
            r.produced.insert(r.produced.end(), passes_[i].writes.begin(), passes_[i].writes.end());
        } else {
            r.culled.push_back({passes_[i].name, passes_[i].idleReason.empty() ? "no requested output reads it"
                                                                               : passes_[i].idleReason});
        }
    }
    return r;
}

} // namespace semshade
