// Echoing input in error messages safely: a name or a field from a file may be binary, or a
// megabyte long. quoteInput() quotes it, escapes every byte that is not printable ASCII and cuts
// it to a bounded length, so a message stays one readable line whatever the input.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace haptictwin {

/// Longest part of an input echoed in a message (bytes of the input, before escaping).
inline constexpr std::size_t kMaxQuotedInputBytes = 80;

/// `text` in single quotes; bytes outside printable ASCII (and the quote and backslash) escaped
/// as \n, \t, \r, \\, \' or \xNN; longer than `max_bytes`: the first `max_bytes` bytes, then
/// "... (N bytes)". Example: quoteInput("a\x01b") is 'a\x01b'.
inline std::string quoteInput(std::string_view text, std::size_t max_bytes = kMaxQuotedInputBytes) {
  static const char kHex[] = "0123456789abcdef";
  std::string out = "'";
  const std::string_view shown = text.substr(0, max_bytes);
  for (const char ch : shown) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\'':
        out += "\\'";
        break;
      default:
        if (c >= 0x20 && c < 0x7f) {
          out += ch;
        } else {
          out += "\\x";
          out += kHex[c >> 4];
          out += kHex[c & 0xf];
        }
    }
  }
  out += "'";
  if (shown.size() < text.size()) out += "... (" + std::to_string(text.size()) + " bytes)";
  return out;
}

/// Longest path echoed whole in a message (bytes): PATH_MAX on Linux, so that a real path is
/// never cut, while a megabyte "path" from a file still is.
inline constexpr std::size_t kMaxQuotedPathBytes = 4096;

/// `text` as written when it is printable ASCII of at most `max_bytes` bytes (names, numbers:
/// "dt = fast"), else quoteInput(text, max_bytes).
inline std::string shownInput(std::string_view text, std::size_t max_bytes = kMaxQuotedInputBytes) {
  // Decided by the text, not by the quoted length: cutting and escaping can add up to exactly
  // the two quotes' length by coincidence.
  bool as_written = text.size() <= max_bytes;
  for (std::size_t i = 0; as_written && i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    as_written = c >= 0x20 && c < 0x7f && c != '\'' && c != '\\';
  }
  return as_written ? std::string(text) : quoteInput(text, max_bytes);
}

/// A path for a message ("<path>: cannot create file"): as written unless it is binary or
/// longer than kMaxQuotedPathBytes.
inline std::string shownPath(std::string_view path) {
  return shownInput(path, kMaxQuotedPathBytes);
}

}  // namespace haptictwin
