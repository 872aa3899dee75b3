// Fault injection of haptictwin-device-sim, for the tests only (not part of the bridge
// template): network faults on the samples (loss, duplicates, reordering, malformed datagrams),
// a sensor outage and a process restart, through the bridge loop's BridgeFaults seam.
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <string>

#include "bridge_loop.hpp"
#include "haptictwin/node/link_report.hpp"
#include "haptictwin/node/packet_auth.hpp"
#include "simulated_robot.hpp"

namespace haptictwin {

struct Faults {
  double loss = 0.0, duplicate = 0.0, reorder = 0.0, malformed = 0.0;  // probabilities per packet
  // Both timed by the wall clock since the grip, not by the hand's steps: a simulator that falls
  // behind real time on a busy machine would otherwise inject them late, after a short session.
  double outage_at_s = -1.0, outage_for_s = 0.0;  // s since the grip: no samples sent
  double restart_at_s = -1.0;  // s since the grip: forget the session, as a process restart
  std::string restart_offset = "0,0,0,0,0,0";  // where the robot is after the restart
  Eigen::Isometry3d restart_offset_X = Eigen::Isometry3d::Identity();  // restart_offset, parsed
  unsigned seed = 7;
};

/// What the faults did.
struct FaultCounts {
  std::uint64_t lost = 0, duplicated = 0, reordered = 0, malformed = 0;
  std::uint64_t outage_skipped = 0, restarts = 0;
  LinkSessionStats link_before_restarts;  ///< counters of the sessions a restart forgot
};

/// The faults of `f` applied to the bridge serving `robot`; a restart makes a new session with
/// `auth` (may be null) and `link_config`, as a new process would.
class FaultInjector : public BridgeFaults {
 public:
  FaultInjector(const Faults& f, SimulatedBridgeRobot& robot, PacketAuthenticator* auth,
                const DeviceLinkConfig& link_config)
      : f_(f), robot_(robot), auth_(auth), link_config_(link_config), rng_(f.seed) {}

  /// At restart_at_s after the grip, once: forgets the session (no binding, sequences from 1),
  /// the setpoint and the grip; the robot stays where it was, moved by restart_offset.
  bool restartAfterPeriod(BridgeLink& link) override;
  /// True (and counted) while the sensor outage withholds samples.
  bool withholdSample() override;
  /// Sends the sample, or not, or changed, or twice, or after the next one.
  bool send(UdpSocket& socket, const UdpEndpoint& to, std::uint8_t* buf, std::size_t len) override;

  const FaultCounts& getCounts() const { return n_; }
  /// How far apart the samples around the outage were sent (s), bracketed by the clock readings
  /// around each send (tests measure against it); < 0 when there was none.
  double getOutageGapMin_s() const { return outage_gap_min_s_; }
  double getOutageGapMax_s() const { return outage_gap_max_s_; }

 private:
  Faults f_;
  SimulatedBridgeRobot& robot_;
  PacketAuthenticator* auth_;
  DeviceLinkConfig link_config_;
  FaultCounts n_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::array<std::uint8_t, kMaxPacketSize> held_{};
  std::size_t held_len_ = 0;
  std::int64_t last_before_send_ns_ = 0, last_after_send_ns_ = 0;
  double outage_gap_min_s_ = -1.0, outage_gap_max_s_ = -1.0;
  bool restarted_ = false;
  std::int64_t grip_ns_ = -1;  ///< monotonic time the hand was first seen gripping (-1: not yet)

  /// Wall-clock time since the grip (s); < 0 while the hand does not grip.
  double calcTimeSinceGrip_s();
};

}  // namespace haptictwin
