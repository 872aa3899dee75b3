#include "node_reach_check.hpp"

#include <cmath>
#include <memory>
#include <sstream>

#include "haptictwin/io/number_text.hpp"
#include "haptictwin/sim/rotation_math.hpp"

namespace haptictwin::app {

std::optional<HapticRobotSpec> reachCheckRobot(const NodeOptions& o) {
  const bool ros2_joint_states =
      o.device == kRos2Device && o.ros2.pose_source == FlangePoseSource::kJointState;
  if (o.settings.count("haptic-robot") || ros2_joint_states) return o.haptic_robot;
  return std::nullopt;
}

std::string checkInitialReach(const HapticRobotSpec& robot, const IkSettings& settings,
                              const Eigen::Isometry3d& X_HF_setpoint) {
  const auto model = std::make_shared<const RobotModel>(loadHapticRobotOption(robot));
  const HapticRobotIk ik(model, settings);
  const IkSolution s = ik.solve(X_HF_setpoint, hapticRobotHome(robot, *model));
  std::ostringstream out;
  out.precision(4);
  const Eigen::Vector3d& p = X_HF_setpoint.translation();
  const Eigen::Vector3d rpy = calcRollPitchYaw(X_HF_setpoint.linear());
  const double distance = (p - model->getJoint(0).X_PJ.translation()).norm();
  if (s.reach == Reach::kReachable) {
    out << "the haptic robot " << model->getRobotName() << " reaches the twin's initial flange pose"
        << ": joint margin ";
    if (s.limiting_joint >= 0) {
      const Joint& j = model->getJoint(s.limiting_joint);
      out << s.joint_margin << " " << positionUnit(j.type) << " (" << j.name << ")";
    } else {
      out << "none (no joint has limits)";
    }
    out << ", condition number " << s.condition_number << " (at most "
        << shortestText(settings.max_condition_number) << ")";
    return out.str();
  }
  out << "the twin's initial flange pose X_HF* = (" << p.x() << ", " << p.y() << ", " << p.z()
      << ") m, roll-pitch-yaw (" << rpy.x() << ", " << rpy.y() << ", " << rpy.z() << ") rad in "
      << model->getRobotName() << "'s " << model->getBaseLink() << ", " << distance
      << " m from its first joint (its reach at most " << ik.getReach_m()
      << " m), is not reachable: ";
  switch (s.reach) {
    case Reach::kNearSingular:
      out << "every solution found is too near a singularity (the best's condition number "
          << s.condition_number << ", above --ik-max-condition "
          << shortestText(settings.max_condition_number) << ")";
      break;
    case Reach::kJointLimits:
      out << "every solution found passes a joint limit (the best is "
          << settings.joint_margin - s.joint_margin << " "
          << positionUnit(model->getJoint(s.limiting_joint).type) << " short of "
          << model->getJoint(s.limiting_joint).name << "'s limit less --ik-joint-margin "
          << shortestText(settings.joint_margin) << ")";
      break;
    default:
      if (s.starts_tried == 0) {
        out << "it is beyond the reach";
      } else {
        out << "no IK solution from " << s.starts_tried << " starts";
      }
  }
  out << ". Place the twin elsewhere (--X_HR), start it elsewhere (--q0) or scale it (--scale): "
         "haptictwin-fit --search finds where it fits (docs/fit.md)";
  throw std::runtime_error(out.str());
}

}  // namespace haptictwin::app
