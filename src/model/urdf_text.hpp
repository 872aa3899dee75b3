// Internal: the URDF text before any XML parser sees it. Reading a file with clear reasons, a
// linear pre-scan that bounds size, element depth and attributes per element (tinyxml recurses
// per nesting level and checks attributes pairwise), and listing input in messages
// (each item through quoteInput, haptictwin/io/quote_input.hpp).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "haptictwin/io/quote_input.hpp"

namespace haptictwin::detail {

/// Largest URDF text accepted (bytes). The largest real-world URDF of the corpus (pr2.urdf) is
/// 133 kB. At this size a hostile file takes a few seconds and a few hundred MB to refuse.
inline constexpr std::size_t kMaxUrdfBytes = std::size_t{8} << 20;  // 8 MiB
/// Deepest element nesting accepted (<robot> is level 1). The corpus reaches 5.
inline constexpr int kMaxUrdfElementDepth = 100;
/// Most attributes on one element. The corpus reaches 12 (pr2).
inline constexpr int kMaxUrdfAttributes = 64;

/// `v` for an error message, with 10 significant digits.
std::string formatValue(double v);

/// The number of the last line of `text` (1 for an empty text; a final newline ends a line).
int lastLineNumber(std::string_view text);

/// Names for an error message: "'a', 'b', ..." in the given order, each through quoteInput,
/// at most `max_names` of them and then "... (N in all)".
std::string quoteList(const std::vector<std::string>& names, std::size_t max_names = 12);

/// Reads a URDF file of at most kMaxUrdfBytes. Throws ModelError "<path>: ..." naming a
/// directory, errno's reason when it cannot be opened or read, or the size limit.
std::string readUrdfFile(const std::string& path);

/// The pre-scan: throws ModelError "<source>[:line]: ..." when the text is empty, larger than
/// kMaxUrdfBytes, contains a NUL byte (not a text file), nests elements deeper than
/// kMaxUrdfElementDepth, has more than kMaxUrdfAttributes on one element, or ends inside a tag,
/// comment, CDATA section or open element ("unexpected end of file at line N"). Linear in the
/// size; it does not check XML well-formedness otherwise (tinyxml does, afterwards).
void checkUrdfText(std::string_view text, const std::string& source);

}  // namespace haptictwin::detail
