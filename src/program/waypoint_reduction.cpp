#include "haptictwin/program/waypoint_reduction.hpp"

// To be written (issue 17).
