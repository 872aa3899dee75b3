// haptictwin-program: the robot program of a recorded session (docs/program.md). Waypoints of the
// twin's joint trajectory, checked against the joints' velocity and acceleration limits, retimed
// to them, written as CSV, JointTrajectory YAML and a velocity plot with a JSON sidecar, and with
// --ros2-publish delivered to a ROS 2 controller. Exit 2 when nothing was published, 1 when the
// files are written but the delivery failed.
#include <iostream>

#include "command_line.hpp"
#include "program_app.hpp"

int main(int argc, char** argv) {
  try {
    return haptictwin::app::runProgramApp(argc, argv, std::cout, std::cerr);
  } catch (const std::exception& e) {
    std::cerr << "haptictwin-program: " << haptictwin::app::describeFailure(e) << "\n";
  }
  return 2;
}
