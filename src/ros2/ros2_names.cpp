#include "haptictwin/ros2/ros2_names.hpp"

#include <stdexcept>

#include "haptictwin/io/quote_input.hpp"

namespace haptictwin {
namespace {

bool isTokenChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

// Why `name` is not a fully qualified ROS 2 topic name, or nullptr.
const char* topicNameProblem(const std::string& name) {
  if (name.empty()) return "is empty";
  if (name.front() != '/') return "must be absolute (start with '/')";
  if (name.size() == 1) return "names no topic (only '/')";
  if (name.back() == '/') return "must not end with '/'";
  bool token_start = true;
  for (std::size_t i = 1; i < name.size(); ++i) {
    const char c = name[i];
    if (c == '/') {
      if (token_start) return "must not contain '//'";
      token_start = true;
      continue;
    }
    if (!isTokenChar(c)) return "may contain only letters, digits, '_' and '/'";
    if (token_start && c >= '0' && c <= '9') return "has a token starting with a digit";
    token_start = false;
  }
  return nullptr;
}

}  // namespace

void checkRos2TopicName(const std::string& field, const std::string& name) {
  if (const char* problem = topicNameProblem(name)) {
    throw std::invalid_argument(field + " " + quoteInput(name) + " " + problem +
                                ": a ROS 2 topic name is '/' then tokens of letters, digits and "
                                "'_' (not starting with a digit) separated by '/', e.g. "
                                "'/haptictwin/joint_states'");
  }
}

std::string toDdsTopicName(const std::string& ros_topic) {
  return kRos2TopicPrefix + ros_topic;
}

}  // namespace haptictwin
