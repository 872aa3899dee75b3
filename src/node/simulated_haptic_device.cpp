#include "haptictwin/node/simulated_haptic_device.hpp"

#include <utility>

namespace haptictwin {

SimulatedHapticDevice::SimulatedHapticDevice(SimulatedStation station)
    : station_(std::move(station)) {}

void SimulatedHapticDevice::poll(std::int64_t now_ns, DeviceReading& reading) noexcept {
  const std::uint64_t k = station_.getNumSteps();
  const bool in_outage = k >= outage_from_ && k - outage_from_ < outage_count_;
  reading.fresh = new_sample_ && !in_outage;
  new_sample_ = false;
  if (!reading.fresh) return;
  ++stats_.received;
  reading.valid = true;
  reading.session_id = kSessionId;
  reading.t_ns = now_ns;
  reading.wrench_F_H = asReported(reports_, station_.getMeasuredWrench_F_H());
  reading.X_HF = station_.getX_HF();
  reading.flags = kDeviceReady;
  if (k >= fault_from_ && k - fault_from_ < fault_count_) {
    reading.wrench_F_H = bogus_;
    reading.flags |= kSensorFault;
  }
}

void SimulatedHapticDevice::send(std::int64_t /*now_ns*/, const DeviceCommand& command) noexcept {
  station_.applyCommand(command);
  station_.step();
  new_sample_ = true;
  ++stats_.sent;
}

}  // namespace haptictwin
