#include "haptictwin/io/closest_names.hpp"

#include <algorithm>
#include <cctype>
#include <tuple>

#include "haptictwin/io/quote_input.hpp"

namespace haptictwin {
namespace {

// Shorter names match too much by containment ("a" is in every name): edit distance only.
constexpr std::size_t kMinContainedNameBytes = 3;

std::string lower(const std::string& s) {
  std::string out = s;
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// Optimal-string-alignment distance: edits of single bytes plus swaps of neighbours.
std::size_t editDistance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::size_t> prev2(m + 1), prev(m + 1), row(m + 1);
  for (std::size_t j = 0; j <= m; ++j) prev[j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    row[0] = i;
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      row[j] = std::min({prev[j] + 1, row[j - 1] + 1, prev[j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        row[j] = std::min(row[j], prev2[j - 2] + 1);
      }
    }
    prev2.swap(prev);
    prev.swap(row);
  }
  return prev[m];
}

}  // namespace

std::vector<std::string> closestNames(const std::string& typed,
                                      const std::vector<std::string>& candidates,
                                      std::size_t max_count) {
  const std::string t = lower(typed);
  // (containment first, then distance, then name)
  std::vector<std::tuple<int, std::size_t, std::string>> ranked;
  for (const std::string& name : candidates) {
    if (name == typed || name.empty() || t.empty()) continue;
    const std::string c = lower(name);
    const std::size_t longer = std::max(c.size(), t.size());
    const bool long_enough = std::min(c.size(), t.size()) >= kMinContainedNameBytes;
    if (long_enough && (c.find(t) != std::string::npos || t.find(c) != std::string::npos)) {
      ranked.emplace_back(0, longer - std::min(c.size(), t.size()), name);
    } else if (c.size() <= kMaxComparedNameBytes && t.size() <= kMaxComparedNameBytes) {
      const std::size_t d = editDistance(t, c);
      if (d <= std::max<std::size_t>(1, longer / 3)) ranked.emplace_back(1, d, name);
    }
  }
  std::sort(ranked.begin(), ranked.end());
  ranked.erase(std::unique(ranked.begin(), ranked.end()), ranked.end());
  std::vector<std::string> out;
  for (const auto& r : ranked) {
    if (out.size() == max_count) break;
    out.push_back(std::get<2>(r));
  }
  return out;
}

std::string didYouMean(const std::string& typed, const std::vector<std::string>& candidates,
                       const std::string& prefix) {
  const std::vector<std::string> names = closestNames(typed, candidates);
  if (names.empty()) return "";
  std::string out = "did you mean ";
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? " or " : ", ";
    out += quoteInput(prefix + names[i]);
  }
  return out + "?";
}

std::string knownAndClosest(const std::string& typed, const std::vector<std::string>& known,
                            const std::string& label) {
  std::string list;
  for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
  const std::string hint = didYouMean(typed, known);
  return " (" + label + ": " + list + ")" + (hint.empty() ? "" : "; " + hint);
}

}  // namespace haptictwin
