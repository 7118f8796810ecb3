// "Did you mean" suggestions for misspelt keys, shapes and material names.
#pragma once

#include <string>
#include <vector>

namespace ooze::scene_impl {

// Optimal-string-alignment edit distance (insertions, deletions, substitutions and
// transpositions of adjacent characters each cost 1).
std::size_t edit_distance(const std::string& a, const std::string& b);

// The candidate closest to word when it is close enough to be a plausible typo
// (at most 1 edit for words up to 3 characters, 2 up to 8, else 3), else "".
std::string closest_match(const std::string& word, const std::vector<std::string>& candidates);

// " (did you mean \"x\"?)" or "".
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

// "\"a\", \"b\" or \"c\"".
std::string quoted_list(const std::vector<std::string>& words);

}  // namespace ooze::scene_impl
