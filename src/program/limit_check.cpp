#include "haptictwin/program/limit_check.hpp"

// To be written (issue 17).
