#include "haptictwin/program/program_csv.hpp"

// To be written (issue 17).
