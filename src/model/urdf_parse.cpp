#include "urdf_parse.hpp"

#include <console_bridge/console.h>

#include <mutex>

#include "haptictwin/errors.hpp"
#include "urdf_text.hpp"

namespace haptictwin::detail {
namespace {

// urdfdom reports problems through console_bridge, which is process-global and not thread-safe:
// one parse at a time, with a handler that collects the messages for our exception text.
std::mutex& parserMutex() {
  static std::mutex m;
  return m;
}

class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      if (!messages.empty()) messages += "; ";
      messages += text;
    }
  }
  std::string messages;
};

}  // namespace

ParsedUrdf parseUrdf(const std::string& xml, const std::string& source) {
  checkUrdfText(xml, source);
  ParsedUrdf out{nullptr, checkUrdfXml(xml, source)};
  std::lock_guard<std::mutex> lock(parserMutex());
  CollectingHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    handler.messages += std::string(handler.messages.empty() ? "" : "; ") + e.what();
    model.reset();
  }
  console_bridge::restorePreviousOutputHandler();
  if (!model) {
    throw ModelError(source + ": invalid URDF: " +
                     (handler.messages.empty() ? std::string("urdfdom rejected it")
                                               : quoteInput(handler.messages, 400)));
  }
  out.model = std::move(model);
  return out;
}

urdf::ModelInterfaceSharedPtr parseUrdfText(const std::string& xml, const std::string& source) {
  return parseUrdf(xml, source).model;
}

Eigen::Isometry3d toIsometry(const urdf::Pose& pose, double scale) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const urdf::Rotation& r = pose.rotation;
  X.linear() = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
  X.translation() = scale * Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

}  // namespace haptictwin::detail
