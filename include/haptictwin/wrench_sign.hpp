// The wrench's sign: the one definition every other place refers to (Twin::step,
// DeviceReading, the protocol's SensorPacket, NodeRecord, the CSV and wrench-log columns,
// docs/node.md "Wrench sign").
//
// THE CONVENTION. wrench_F_H = [f (N); m (N m)] is the wrench the OPERATOR APPLIES TO THE
// HANDLE, measured at F (the moment is about F's origin) and expressed in H. Pushing the handle
// along +x of H gives f_x > 0, and the twin's E then moves along +x of H (through X_HR).
//
// A force/torque sensor may instead report the REACTION, the wrench the handle exerts on the
// hand (the same vector with the opposite sign). Such a sensor is declared with
// `--sensor-reports reaction`; the node negates its readings at one place, right after the
// device's poll, so that everything downstream (the raw column, the tare, the conditioning, the
// twin, the wrench log for replays) is in the applied convention.
#pragma once

#include <cstdint>
#include <string>

#include "haptictwin/types.hpp"

namespace haptictwin {

/// What a force/torque sensor's reading means.
enum class SensorReports : std::uint8_t {
  kApplied = 0,   ///< the wrench the operator applies to the handle (the convention above)
  kReaction = 1,  ///< its reaction: minus the applied wrench
};

/// "applied" or "reaction".
const char* toString(SensorReports reports);
/// Inverse of toString(). Throws std::invalid_argument naming `what` (e.g. "--sensor-reports"; ""
/// when the caller names it),
/// the value (shortened, escaped) and the known values.
SensorReports parseSensorReports(const std::string& text, const std::string& what);

/// A reading in the sensor's convention -> the applied convention, in place (negated for
/// kReaction) [N; N m]. Never allocates or throws.
inline void convertToApplied(SensorReports reports, Vector6d& wrench_F_H) noexcept {
  if (reports == SensorReports::kReaction) wrench_F_H = -wrench_F_H;
}

/// What a sensor of convention `reports` reads when the operator applies `applied_F_H` [N; N m]
/// (the simulated sensors of --sensor-reports). The inverse of convertToApplied().
inline Vector6d asReported(SensorReports reports, const Vector6d& applied_F_H) noexcept {
  return reports == SensorReports::kReaction ? Vector6d(-applied_F_H) : applied_F_H;
}

}  // namespace haptictwin
