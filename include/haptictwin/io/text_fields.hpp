// What the key = value readers (the batch manifest, --config files) and the CSV readers share:
// how a field is trimmed, and how long a key = value line may be.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace haptictwin {

/// Longest "key = value" line (bytes, without the line break) of a manifest or a --config file:
/// room for a key and a PATH_MAX (4096) path.
inline constexpr std::size_t kMaxKeyValueLineBytes = 8192;

/// `text` without leading and trailing blanks (space, tab, carriage return).
inline std::string trimBlanks(std::string_view text) {
  const auto b = text.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return std::string();
  return std::string(text.substr(b, text.find_last_not_of(" \t\r") - b + 1));
}

}  // namespace haptictwin
