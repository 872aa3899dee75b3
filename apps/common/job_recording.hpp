// The recording of a batch job: the trajectory streamed to its staged CSV in chunks, and the q
// history that the waypoint reduction needs, kept only when waypoints are written.
#pragma once

#include <cstddef>
#include <ostream>
#include <vector>

#include "haptictwin/io/csv_block_writer.hpp"
#include "haptictwin/io/trajectory_recorder.hpp"
#include "haptictwin/twin.hpp"

namespace haptictwin::app {

class JobRecording {
 public:
  /// Writes the CSV header to `csv` now. `rows`: the rows the job will record (its steps + 1);
  /// `record_actual_pose`: the haptic robot's flange pose is a column (target paths).
  /// `keep_q`: keep every step's q for writeWaypoints() (bounded by kMaxRecordingBytes: throws
  /// std::invalid_argument beyond it). `every` (>= 1, else std::invalid_argument): the CSV keeps
  /// rows 0, every, 2 every, ... and the last of the `rows` (--output-every); the kept q are every
  /// row's. `with_contact`: the twin has a ContactModel (the CSV's contact columns).
  JobRecording(const Twin& twin, std::size_t rows, bool record_actual_pose, std::ostream& csv,
               bool keep_q, std::size_t every = 1, bool with_contact = false);

  /// Records the twin's state after a step that received wrench_F_H (N, N m), and the haptic
  /// robot's flange pose in H when recorded: the CSV row only when it is one the CSV keeps.
  /// Writes a chunk to the CSV when one is full.
  void record(const Vector6d& wrench_F_H, const Eigen::Isometry3d* X_HF_actual = nullptr);

  /// Writes the rows not yet written, after the last record(). Throws std::logic_error unless
  /// exactly the announced `rows` were recorded (else the CSV's last row would not be the final
  /// state).
  void finish();

  /// The waypoints of the kept q within `tolerance` (rad or m) as CSV (writeWaypointsCsv).
  void writeWaypoints(std::ostream& out, double tolerance) const;

 private:
  void flush();

  const Twin& twin_;
  std::size_t n_;
  TrajectoryRecorder recorder_;
  std::ostream& csv_;
  CsvBlockWriter rows_;  ///< the block of csv_, allocated once per job
  bool keep_q_;
  std::size_t every_, last_row_, next_row_ = 0;
  std::vector<double> times_, q_;
};

}  // namespace haptictwin::app
