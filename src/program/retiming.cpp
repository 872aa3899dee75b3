#include "haptictwin/program/retiming.hpp"

// To be written (issue 17).
