#include "haptictwin/program/joint_samples.hpp"

// To be written (issue 17).
