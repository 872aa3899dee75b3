// "Did you mean ...?": the names closest to a mistyped one (an option, a key, a link, a model),
// so that an error can say what to type instead.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace haptictwin {

/// Most names closestNames() returns by default.
inline constexpr std::size_t kMaxSuggestedNames = 3;

/// The candidates that `typed` plausibly meant, best first, at most `max_count`. Case is
/// ignored. A candidate is plausible when it contains `typed` or `typed` contains it (both at
/// least 3 bytes long; closest
/// length first: "r_gripper" -> "r_gripper_palm_link"), or when its edit distance (insertions,
/// deletions, substitutions and swaps of neighbours) is at most a third of the longer name and
/// at least 1 ("--duraton" -> "duration"). Ties: the shorter distance, then the name. Names
/// longer than kMaxComparedNameBytes are compared by containment only (the cost stays bounded
/// for any input). `typed` itself is never suggested.
std::vector<std::string> closestNames(const std::string& typed,
                                      const std::vector<std::string>& candidates,
                                      std::size_t max_count = kMaxSuggestedNames);

/// Longest name compared by edit distance (bytes).
inline constexpr std::size_t kMaxComparedNameBytes = 128;

/// "did you mean 'a', 'b' or 'c'?" for the closest names (each written as `prefix` + name and
/// quoted as input is: quoteInput), or "" when none is plausible.
std::string didYouMean(const std::string& typed, const std::vector<std::string>& candidates,
                       const std::string& prefix = "");

/// " (known: a, b, c); did you mean 'b'?" (without the hint when none is close): every value
/// refused for not being one of `known` ends so, the list first (`label`: "known", "built-in").
std::string knownAndClosest(const std::string& typed, const std::vector<std::string>& known,
                            const std::string& label = "known");

}  // namespace haptictwin
