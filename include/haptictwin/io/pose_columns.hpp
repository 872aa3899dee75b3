// How every recording and view writes a pose: seven numbers, the position p (m) then the unit
// quaternion w, x, y, z, in columns named p_<frames>_x ... quat_<frames>_z.
#pragma once

#include <string>
#include <vector>

#include "haptictwin/types.hpp"

namespace haptictwin {

/// Appends p_<frames>_x, _y, _z, quat_<frames>_w, _x, _y, _z (e.g. frames = "RE").
void appendPoseColumns(std::vector<std::string>& columns, const std::string& frames);

/// Writes X's position and quaternion (w first) to out[0..6]; returns out + 7. Never allocates.
double* storePose(const Eigen::Isometry3d& X, double* out) noexcept;

}  // namespace haptictwin
