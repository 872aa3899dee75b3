#include "haptictwin/program/joint_program.hpp"

// To be written (issue 17).
