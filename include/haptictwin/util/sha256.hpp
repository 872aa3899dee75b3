// SHA-256 (FIPS 180-4) of a file or a string, as lower-case hex: the batch sidecars record which
// exact model file a trajectory came from.
#pragma once

#include <string>

namespace haptictwin {

std::string sha256Hex(const std::string& bytes);

/// Throws std::runtime_error naming the path when the file cannot be read.
std::string sha256HexOfFile(const std::string& path);

}  // namespace haptictwin
