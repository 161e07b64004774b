// "did you mean ...?" for mistyped flags, commands, parameters and preset names: the closest
// candidate by edit distance, if it is close enough to be a typo.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace semshade::io {

/// Levenshtein distance (insertions, deletions, substitutions each cost 1).
size_t editDistance(std::string_view a, std::string_view b);
/// The candidate nearest to `query`, or "" when none is within `maxEdits` edits (by default
/// max(2, |query|/3): farther than that is another word, not a typo).
std::string closestName(std::string_view query, const std::vector<std::string>& candidates,
                        size_t maxEdits = 0);

} // namespace semshade::io
