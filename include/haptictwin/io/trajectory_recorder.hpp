// Records the twin's trajectory into storage reserved up front, so recording inside a control
// loop never allocates. Written out by writeTrajectoryCsv() (docs/csv-schema.md). The storage is
// bounded (kMaxRecordingBytes); a long job streams: it records a chunk, writes it, clear()s.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "haptictwin/twin.hpp"

namespace haptictwin {

/// Most memory (bytes) one recording held in memory may take: 1 GiB, a quarter of a small
/// machine's RAM. For a 7-joint arm (43 columns, 344 bytes a row) that is 3.1e6 rows, 52 min at
/// 1 kHz; longer sessions stream or record every N-th step.
inline constexpr std::size_t kMaxRecordingBytes = std::size_t{1} << 30;

/// Throws std::invalid_argument "<what>: ..." naming the rows, the bytes and the limit unless
/// `rows` rows of `values_per_row` doubles fit in kMaxRecordingBytes (no overflow on the way).
void checkRecordingSize(std::size_t rows, std::size_t values_per_row, const std::string& what);

class TrajectoryRecorder {
 public:
  /// Reserves room for `capacity_rows` samples of a chain with `model`'s joints. With
  /// `with_haptic_robot`, seven more columns hold the haptic robot's actual flange pose. With
  /// `with_contact` (a twin built with a ContactModel), three columns after the limit columns
  /// hold its engine's ContactReport: contact_count (-), contact_max_penetration_m (m),
  /// contact_normal_force_N (N) (docs/csv-schema.md); without, the columns are as before. Throws
  /// std::invalid_argument (checkRecordingSize) when that storage would exceed
  /// kMaxRecordingBytes: it never allocates a wrapped or unbounded size.
  TrajectoryRecorder(const RobotModel& model, std::size_t capacity_rows,
                     bool with_haptic_robot = false, bool with_contact = false);

  /// Appends one sample of the twin's state after a step, with the wrench measured at F in H
  /// that the step received, and (when recording it) the haptic robot's actual flange pose.
  /// Never allocates or throws; when full, counts the sample as dropped.
  void record(const Twin& twin, const Vector6d& wrench_F_H,
              const Eigen::Isometry3d* X_HF_actual = nullptr) noexcept;

  /// Forgets the recorded rows (the storage is kept): the next chunk of a streamed recording.
  void clear() noexcept { num_rows_ = 0; }
  bool isFull() const { return num_rows_ >= capacity_; }

  std::size_t getNumRows() const { return num_rows_; }
  std::size_t getCapacity() const { return capacity_; }
  std::uint64_t getNumDropped() const { return num_dropped_; }
  int getNumColumns() const { return static_cast<int>(columns_.size()); }
  const std::vector<std::string>& getColumnNames() const { return columns_; }
  /// Value of column `col` in row `row` (column order as getColumnNames()).
  double get(std::size_t row, int col) const {
    return data_[row * columns_.size() + static_cast<std::size_t>(col)];
  }
  /// Index of a column by name, -1 when absent.
  int findColumn(const std::string& name) const;
  bool hasContactColumns() const { return with_contact_; }

 private:
  int n_;
  bool with_haptic_robot_;
  bool with_contact_;
  std::vector<std::string> columns_;
  std::vector<double> data_;
  std::size_t capacity_;
  std::size_t num_rows_ = 0;
  std::uint64_t num_dropped_ = 0;
};

}  // namespace haptictwin
