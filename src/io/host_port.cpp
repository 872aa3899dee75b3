#include "haptictwin/io/host_port.hpp"
#include "haptictwin/io/quote_input.hpp"

#include <stdexcept>

namespace haptictwin {

HostPort parseHostPort(const std::string& option, const std::string& text,
                       const std::string& default_host) {
  const auto fail = [&] {
    return std::invalid_argument("--" + option + ": expected " +
                                 (default_host.empty() ? "HOST:PORT" : "[HOST:]PORT") +
                                 " with a port in 0..65535, got " + quoteInput(text));
  };
  HostPort out;
  std::string port = text;
  const auto colon = text.rfind(':');
  if (colon != std::string::npos) {
    out.host = text.substr(0, colon);
    port = text.substr(colon + 1);
    if (out.host.size() >= 2 && out.host.front() == '[' && out.host.back() == ']') {
      out.host = out.host.substr(1, out.host.size() - 2);
    }
    if (out.host.empty()) throw fail();
  } else if (default_host.empty()) {
    throw fail();
  } else {
    out.host = default_host;
  }
  if (port.empty() || port.size() > 5 ||
      port.find_first_not_of("0123456789") != std::string::npos || std::stoi(port) > 65535) {
    throw fail();
  }
  out.port = static_cast<std::uint16_t>(std::stoi(port));
  return out;
}

}  // namespace haptictwin
