#include "haptictwin/ros2/joint_trajectory_publisher.hpp"

// To be written (issue 17).
