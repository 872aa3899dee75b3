#include "haptictwin/io/trajectory_recorder.hpp"

#include <limits>
#include <stdexcept>

#include "haptictwin/io/pose_columns.hpp"

namespace haptictwin {

void checkRecordingSize(std::size_t rows, std::size_t values_per_row, const std::string& what) {
  const std::size_t row_bytes = values_per_row * sizeof(double);
  // Division, not multiplication: rows * row_bytes may wrap.
  if (row_bytes != 0 && rows > kMaxRecordingBytes / row_bytes) {
    throw std::invalid_argument(
        what + ": " + std::to_string(rows) + " rows of " + std::to_string(row_bytes) +
        " bytes exceed the in-memory limit of " + std::to_string(kMaxRecordingBytes) +
        " bytes (docs/limits.md): at most " + std::to_string(kMaxRecordingBytes / row_bytes) +
        " rows; record fewer steps");
  }
}

TrajectoryRecorder::TrajectoryRecorder(const RobotModel& model, std::size_t capacity_rows,
                                       bool with_haptic_robot, bool with_contact)
    : n_(model.getNumJoints()),
      with_haptic_robot_(with_haptic_robot),
      with_contact_(with_contact),
      capacity_(capacity_rows) {
  columns_.push_back("time_s");
  for (const Joint& j : model.getJoints()) columns_.push_back("q_" + j.name);
  for (const Joint& j : model.getJoints()) columns_.push_back("qd_" + j.name);
  for (const Joint& j : model.getJoints()) columns_.push_back("limit_" + j.name);
  if (with_contact_) {
    for (const char* c : {"contact_count", "contact_max_penetration_m", "contact_normal_force_N"})
      columns_.push_back(c);
  }
  appendPoseColumns(columns_, "RE");
  appendPoseColumns(columns_, "HF_setpoint");
  for (const char* c : {"x", "y", "z"}) columns_.push_back(std::string("f_F_H_") + c);
  for (const char* c : {"x", "y", "z"}) columns_.push_back(std::string("m_F_H_") + c);
  columns_.push_back("step_status");
  if (with_haptic_robot_) appendPoseColumns(columns_, "HF_actual");
  checkRecordingSize(capacity_, columns_.size(), "trajectory recorder");
  data_.resize(capacity_ * columns_.size());
}

int TrajectoryRecorder::findColumn(const std::string& name) const {
  for (size_t i = 0; i < columns_.size(); ++i) {
    if (columns_[i] == name) return static_cast<int>(i);
  }
  return -1;
}

void TrajectoryRecorder::record(const Twin& twin, const Vector6d& wrench_F_H,
                                const Eigen::Isometry3d* X_HF_actual) noexcept {
  if (num_rows_ >= capacity_) {
    ++num_dropped_;
    return;
  }
  double* out = &data_[num_rows_ * columns_.size()];
  *out++ = twin.getTime();
  for (int i = 0; i < n_; ++i) *out++ = twin.getQ()[i];
  for (int i = 0; i < n_; ++i) *out++ = twin.getQd()[i];
  for (int i = 0; i < n_; ++i) {
    *out++ = static_cast<double>(twin.getLimitStates()[static_cast<size_t>(i)]);
  }
  if (with_contact_) {
    const ContactReport& contact = twin.getEngine().getContactReport();
    *out++ = static_cast<double>(contact.count);
    *out++ = contact.max_penetration_m;
    *out++ = contact.normal_force_N;
  }
  out = storePose(twin.getX_RE(), out);
  out = storePose(twin.getX_HF_setpoint(), out);
  for (int k = 0; k < 6; ++k) *out++ = wrench_F_H[k];
  *out++ = static_cast<double>(twin.getLastStepStatus());
  if (with_haptic_robot_) {
    out = storePose(X_HF_actual ? *X_HF_actual : twin.getX_HF_setpoint(), out);
  }
  ++num_rows_;
}

}  // namespace haptictwin
