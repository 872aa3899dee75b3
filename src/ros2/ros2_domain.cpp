#include "haptictwin/ros2/ros2_domain.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>

#include "haptictwin/io/quote_input.hpp"

namespace haptictwin {

int resolveRos2DomainId(int configured, const char* env_value) {
  if (configured < -1 || configured > kMaxRos2DomainId) {
    throw std::invalid_argument("domain_id " + std::to_string(configured) +
                                " is not a DDS domain: give 0 to " +
                                std::to_string(kMaxRos2DomainId) + ", or -1 for ROS_DOMAIN_ID");
  }
  if (configured >= 0) return configured;
  if (env_value == nullptr || *env_value == '\0') return 0;
  const std::string text = env_value;
  bool digits = text.size() <= 3;
  for (const char c : text) digits = digits && c >= '0' && c <= '9';
  const int value = digits ? std::stoi(text) : -1;
  if (value < 0 || value > kMaxRos2DomainId) {
    throw std::invalid_argument("ROS_DOMAIN_ID " + quoteInput(text) +
                                " is not a DDS domain: " + "set it to an integer from 0 to " +
                                std::to_string(kMaxRos2DomainId) +
                                " (the domain of the ROS 2 robot), or unset it for 0");
  }
  return value;
}

int resolveRos2DomainId(int configured) {
  return resolveRos2DomainId(configured, std::getenv("ROS_DOMAIN_ID"));
}

}  // namespace haptictwin
