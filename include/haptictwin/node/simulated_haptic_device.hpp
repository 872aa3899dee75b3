// The simulated haptic robot in the node's own process: one SimulatedStation stepped once per
// node cycle. An optional sensor outage (no fresh samples in a time window) exercises the
// watchdog without a network.
#pragma once

#include <limits>

#include "haptictwin/node/haptic_device.hpp"
#include "haptictwin/node/simulated_station.hpp"
#include "haptictwin/wrench_sign.hpp"

namespace haptictwin {

class SimulatedHapticDevice final : public HapticDevice {
 public:
  /// The in-process device never restarts: one session for the whole run.
  static constexpr std::uint64_t kSessionId = 1;

  /// The station is stepped in send(), once per node cycle (its period must be the node's).
  explicit SimulatedHapticDevice(SimulatedStation station);

  /// No fresh samples while the station's step count is in [from, from + count) (steps).
  void setOutage(std::uint64_t from_step, std::uint64_t count) {
    outage_from_ = from_step;
    outage_count_ = count;
  }

  /// While the station's step count is in [from, from + count): the samples carry
  /// kSensorFault and read `bogus` [N; N m] instead of the sensor (a faulty sensor).
  void setSensorFault(std::uint64_t from_step, std::uint64_t count, const Vector6d& bogus) {
    fault_from_ = from_step;
    fault_count_ = count;
    bogus_ = bogus;
  }

  /// The simulated sensor reports this convention (wrench_sign.hpp; --sensor-reports).
  void setSensorReports(SensorReports reports) { reports_ = reports; }

  const char* getName() const override { return "simulated"; }
  void poll(std::int64_t now_ns, DeviceReading& reading) noexcept override;
  void send(std::int64_t now_ns, const DeviceCommand& command) noexcept override;
  DeviceLinkStats getLinkStats() const override { return stats_; }

  const SimulatedStation& getStation() const { return station_; }

 private:
  SimulatedStation station_;
  bool new_sample_ = true;
  std::uint64_t outage_from_ = std::numeric_limits<std::uint64_t>::max(), outage_count_ = 0;
  std::uint64_t fault_from_ = std::numeric_limits<std::uint64_t>::max(), fault_count_ = 0;
  Vector6d bogus_ = Vector6d::Zero();
  SensorReports reports_ = SensorReports::kApplied;
  DeviceLinkStats stats_;
};

}  // namespace haptictwin
