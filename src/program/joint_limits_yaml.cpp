#include "haptictwin/program/joint_limits.hpp"

// To be written (issue 17).
