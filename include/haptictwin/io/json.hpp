// The one JSON string quoting the summaries, sidecars and views share.
#pragma once

#include <string>

namespace haptictwin {

/// `s` as a JSON string literal: quotes and backslashes escaped, control characters dropped.
std::string quoteJson(const std::string& s);

}  // namespace haptictwin
