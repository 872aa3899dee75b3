// The option tables of the node's parameters (NodeParameters: loop, sensor conditioning, safety),
// grouped as haptictwin-node's --help shows them, and the namer that lets the library's
// validate() name each parameter by the option a user typed.
#pragma once

#include "haptictwin/node/haptic_node.hpp"
#include "haptictwin/wrench_sign.hpp"
#include "option_table.hpp"

namespace haptictwin::app {

/// --rate, --spin.
const OptionTable<NodeParameters>& nodeLoopTable();
/// --tare ... --max-hold, --sensor-reports (the conditioning of NodeParameters::sensor).
const OptionTable<NodeParameters>& nodeSensorTable();
/// --watchdog, --connect-timeout, the setpoint limits, the ramp, --max-tracking-lag,
/// --max-pose-jump(-rot), --reconnect-timeout.
const OptionTable<NodeParameters>& nodeSafetyTable();
/// The three above: every option of NodeParameters.
const OptionTable<NodeParameters>& nodeParameterTable();

/// --sensor-reports applied|reaction: what the force/torque sensor reports (wrench_sign.hpp);
/// the one entry of haptictwin-node and haptictwin-device-sim.
template <class S>
OptionEntry<S> sensorReportsEntry(SensorReports S::*m, const char* member) {
  return enumValueEntry(
      "sensor-reports", m, member,
      "what the force/torque sensor reports: applied (the wrench the operator applies to the "
      "handle, at F in H) or reaction (its negative, negated by the node on arrival); the "
      "simulated sensor then reports it too (docs/node.md \"Wrench sign\")",
      {SensorReports::kApplied, SensorReports::kReaction},
      [](const std::string& t) { return parseSensorReports(t, ""); });
}

}  // namespace haptictwin::app
