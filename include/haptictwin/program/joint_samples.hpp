// A recorded joint trajectory read back for a robot program: the time and the joint positions of
// every row of a session CSV (haptictwin-run, the closed-loop apps, the node, a batch job, or a
// program or waypoints CSV: anything with `time_s` and one `q_<joint>` per joint of the model;
// other columns are ignored). Strict: every error names file:line, the column and the joint.
#pragma once

#include <cstddef>
#include <cstdint>
#include <istream>
#include <string>
#include <vector>

#include "haptictwin/model/robot_model.hpp"

namespace haptictwin {

/// Joint positions over time, row by row, for the joints of one model in chain order.
struct JointSamples {
  std::vector<std::string> joint_names;  ///< the model's joints, chain order (URDF names)
  std::vector<double> time_s;            ///< s, >= 0, strictly increasing
  std::vector<double> q;                 ///< rad or m: q[row * numJoints() + joint]
  std::vector<std::uint64_t> line;       ///< the file's line of each row (1: the header)
  std::string source;                    ///< the file, as messages name it

  std::size_t numJoints() const { return joint_names.size(); }
  std::size_t numRows() const { return time_s.size(); }
  double at(std::size_t row, std::size_t joint) const { return q[row * numJoints() + joint]; }
};

/// Longest line of a session CSV (bytes): the node's ~100 columns of shortest round-trip numbers
/// take under 3 kB; a line beyond this is not a session CSV.
inline constexpr std::size_t kMaxSessionCsvLineBytes = 64 * 1024;
/// Most rows read (2 h at 1 kHz): each costs (n + 2) doubles held, under 1 GiB for 12 joints.
inline constexpr std::size_t kMaxSessionCsvRows = 7'200'000;

/// Reads `time_s` and `q_<joint>` for every joint of `model` from a CSV with a header line.
/// Throws std::runtime_error "source:line: ..." for: an empty file, a header without `time_s` or
/// without a joint's column (naming the joint, and the model when the file's q_ columns name
/// other joints: "q_foo is not a joint of <model> (did you mean q_bar?)"), a repeated column, a
/// row with the wrong field count, a value that is not a finite number (naming the column), a
/// negative time, a time that does not increase (naming both lines), a NUL byte, a line or row
/// count above the bounds above, and fewer than 2 rows. Blank lines, "\r\n" and a UTF-8 BOM are
/// accepted. Nothing is returned half-read.
JointSamples readJointSamples(std::istream& in, const std::string& source, const RobotModel& model,
                              std::size_t max_rows = kMaxSessionCsvRows);

/// Opens `path` (inputFileProblem() names a missing file, a directory, a FIFO) and reads it.
JointSamples readJointSamples(const std::string& path, const RobotModel& model,
                              std::size_t max_rows = kMaxSessionCsvRows);

}  // namespace haptictwin
