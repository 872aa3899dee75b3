#include "haptictwin/program/velocity_plot.hpp"

// To be written (issue 17).
