#pragma once
// "Did you mean ...?" for a mistyped flag or key: the closest valid name by edit distance.

#include <span>
#include <string>
#include <string_view>

namespace enmpc::sim {

// Optimal-string-alignment distance (Levenshtein with adjacent transpositions): the fewest
// insertions, deletions, substitutions and swaps of neighbours that turn `a` into `b`.
std::size_t edit_distance(std::string_view a, std::string_view b);

// The candidate closest to `word`, or "" when none is close enough to be a likely typo: at most
// max(1, n / 3) edits, n the length of the name without leading dashes and table prefix
// ("sped" of "--sped", "Qq" of "controller.Qq"), and fewer than |word|; ties to the first
// candidate. A candidate
// equal to `word` is skipped (the word was valid but refused for another reason).
std::string closest_name(std::string_view word, std::span<const std::string> candidates);

// " (did you mean X?)" for closest_name(word, candidates), "" when there is none.
std::string did_you_mean(std::string_view word, std::span<const std::string> candidates);

}  // namespace enmpc::sim
