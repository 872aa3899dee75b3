// Network addresses as the apps' options give them: HOST:PORT, [IPv6]:PORT, or a bare PORT.
#pragma once

#include <cstdint>
#include <string>

namespace haptictwin {

struct HostPort {
  std::string host;
  std::uint16_t port = 0;
};

/// Parses "HOST:PORT" or "[v6-address]:PORT"; with a non-empty `default_host` a bare "PORT" too.
/// The port must be decimal digits in 0..65535. Throws std::invalid_argument naming `option`
/// and the text.
HostPort parseHostPort(const std::string& option, const std::string& text,
                       const std::string& default_host = "");

}  // namespace haptictwin
