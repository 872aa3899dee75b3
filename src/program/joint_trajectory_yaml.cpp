#include "haptictwin/program/joint_trajectory_yaml.hpp"

// To be written (issue 17).
