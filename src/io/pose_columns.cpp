#include "haptictwin/io/pose_columns.hpp"

namespace haptictwin {

void appendPoseColumns(std::vector<std::string>& columns, const std::string& frames) {
  for (const char* c : {"x", "y", "z"}) columns.push_back("p_" + frames + "_" + c);
  for (const char* c : {"w", "x", "y", "z"}) columns.push_back("quat_" + frames + "_" + c);
}

double* storePose(const Eigen::Isometry3d& X, double* out) noexcept {
  const Eigen::Quaterniond quat(X.linear());
  for (int k = 0; k < 3; ++k) *out++ = X.translation()[k];
  *out++ = quat.w();
  *out++ = quat.x();
  *out++ = quat.y();
  *out++ = quat.z();
  return out;
}

}  // namespace haptictwin
