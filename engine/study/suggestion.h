#pragma once
// "Did you mean ...?" for unknown keys, parameter paths and names.

#include <string>
#include <string_view>
#include <vector>

namespace buckle::study {

// Levenshtein edit distance (insert, delete, substitute each cost 1).
int edit_distance(std::string_view a, std::string_view b);

// The candidate closest to `word` if it is close enough to be a plausible typo (distance at
// most max(2, |word| / 3)), else an empty string.
std::string closest_match(std::string_view word, const std::vector<std::string>& candidates);

// " (did you mean 'x'?)" or "" — ready to append to a message.
std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates);

}  // namespace buckle::study
