#include "haptictwin/model/artificial_inertia.hpp"

namespace haptictwin {

std::vector<BodyInertia> calcArtificialInertia(const RobotModel& model,
                                               const TwinParameters& params) {
  const int n = model.getNumJoints();
  std::vector<BodyInertia> bodies(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    BodyInertia& b = bodies[static_cast<size_t>(i)];
    if (i + 1 < n) {
      b.mass_kg = params.m_other_kg;
      b.p_com.setZero();
      b.I_com = params.I_other_kgm2 * Eigen::Matrix3d::Identity();
    } else {
      b.mass_kg = params.m_main_kg;
      b.p_com = model.getX_CE().translation();
      b.I_com = params.I_main_kgm2 * Eigen::Matrix3d::Identity();
    }
  }
  return bodies;
}

}  // namespace haptictwin
