#include "peer_wire.hpp"

#include <cstdlib>
#include <ctime>
#include <stdexcept>

namespace haptictwin::peer {

std::int64_t realtimeNow_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

std::string wireTopic(const std::string& ros_name) {
  return "rt" + ros_name;
}

int rosDomainId() {
  const char* text = std::getenv("ROS_DOMAIN_ID");
  if (text == nullptr || *text == '\0') return 0;
  char* end = nullptr;
  const long d = std::strtol(text, &end, 10);
  if (*end != '\0' || d < 0 || d > 232) {
    throw std::invalid_argument(std::string("ROS_DOMAIN_ID '") + text +
                                "': give a domain in 0..232, or unset it for 0");
  }
  return static_cast<int>(d);
}

dds_return_t checkDds(dds_return_t rc, const char* what) {
  if (rc < 0) throw std::runtime_error(std::string(what) + ": " + dds_strretcode(rc));
  return rc;
}

}  // namespace haptictwin::peer
