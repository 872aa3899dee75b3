#include "haptictwin/ros2/ros2_haptic_device.hpp"

#include <string>

#include "haptictwin/ros2/ros2_domain.hpp"

namespace haptictwin {

struct Ros2HapticDevice::Impl {
  Ros2DeviceConfig config;
  std::string name;
};

Ros2HapticDevice::Ros2HapticDevice(const Ros2DeviceConfig& config,
                                   std::shared_ptr<const RobotModel> /*twin*/,
                                   const std::string& /*twin_urdf*/,
                                   const Eigen::Isometry3d& /*X_HR*/)
    : impl_(std::make_unique<Impl>()) {
  config.validate();
  impl_->config = config;
  impl_->name = "ros2:" + std::to_string(resolveRos2DomainId(config.domain_id));
}

Ros2HapticDevice::~Ros2HapticDevice() = default;

const char* Ros2HapticDevice::getName() const {
  return impl_->name.c_str();
}

void Ros2HapticDevice::poll(std::int64_t /*now_ns*/, DeviceReading& reading) noexcept {
  reading.fresh = false;
}

void Ros2HapticDevice::send(std::int64_t /*now_ns*/, const DeviceCommand& /*command*/) noexcept {}

DeviceLinkStats Ros2HapticDevice::getLinkStats() const {
  return {};
}

std::string Ros2HapticDevice::describeConnectFailure() const {
  return "";
}

}  // namespace haptictwin
