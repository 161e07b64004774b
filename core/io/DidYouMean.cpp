#include "io/DidYouMean.hpp"

#include <algorithm>

namespace semshade::io {

size_t editDistance(std::string_view a, std::string_view b) {
    std::vector<size_t> row(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j)
        row[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        size_t diagonal = row[0];
        row[0] = i;
        for (size_t j = 1; j <= b.size(); ++j) {
            const size_t above = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
            diagonal = above;
        }
    }
    return row[b.size()];
}

std::string closestName(std::string_view query, const std::vector<std::string>& candidates, size_t maxEdits) {
    size_t best = (maxEdits > 0 ? maxEdits : std::max<size_t>(2, query.size() / 3)) + 1;
    std::string name;
    for (const auto& c : candidates) {
        const size_t d = editDistance(query, c);
        if (d < best) {
            best = d;
            name = c;
        }
    }
    return name;
}

} // namespace semshade::io
