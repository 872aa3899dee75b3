#include "job_recording.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "haptictwin/io/trajectory_csv.hpp"
#include "waypoints.hpp"

namespace haptictwin::app {
namespace {

// Rows recorded in memory before they are written to the staged CSV: the memory of a job does
// not grow with its length (about 1.6 MB for a 7-joint arm).
constexpr std::size_t kChunkRows = 4096;

}  // namespace

JobRecording::JobRecording(const Twin& twin, std::size_t rows, bool record_actual_pose,
                           std::ostream& csv, bool keep_q, std::size_t every, bool with_contact)
    : twin_(twin),
      n_(static_cast<std::size_t>(twin.getModel().getNumJoints())),
      recorder_(twin.getModel(), std::min(rows, kChunkRows), record_actual_pose, with_contact),
      csv_(csv),
      rows_(csv),
      keep_q_(keep_q),
      every_(every),
      last_row_(rows == 0 ? 0 : rows - 1) {
  if (every_ == 0) throw std::invalid_argument("JobRecording: every must be >= 1 (--output-every)");
  writeTrajectoryCsvHeader(csv_, recorder_);
  if (keep_q_) {
    checkRecordingSize(rows, n_ + 1, "waypoint-tolerance (the q of every step)");
    times_.reserve(rows);
    q_.reserve(rows * n_);
  }
}

void JobRecording::record(const Vector6d& wrench_F_H, const Eigen::Isometry3d* X_HF_actual) {
  const std::size_t row = next_row_++;
  if (row % every_ == 0 || row == last_row_) {  // the last: the final state is always kept
    recorder_.record(twin_, wrench_F_H, X_HF_actual);
    if (recorder_.isFull()) flush();
  }
  if (keep_q_) {
    times_.push_back(twin_.getTime());
    for (std::size_t i = 0; i < n_; ++i) q_.push_back(twin_.getQ()[static_cast<int>(i)]);
  }
}

void JobRecording::flush() {
  writeTrajectoryCsvRows(rows_, recorder_);
  rows_.flush();
  recorder_.clear();
}

void JobRecording::finish() {
  // The last kept row is the final state only if the job recorded exactly the rows it announced.
  if (next_row_ != last_row_ + 1) {
    throw std::logic_error("JobRecording: " + std::to_string(next_row_) + " rows recorded, " +
                           std::to_string(last_row_ + 1) + " announced");
  }
  flush();
}

void JobRecording::writeWaypoints(std::ostream& out, double tolerance) const {
  writeWaypointsCsv(out, twin_.getModel(), times_, q_, tolerance);
}

}  // namespace haptictwin::app
