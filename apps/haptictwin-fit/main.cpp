// haptictwin-fit: does the programmed robot fit the haptic robot, and where to put it
// (docs/fit.md). Exit 0 when it fits, 1 when it does not (the report and files are written), 2
// for an error (nothing written).
#include <iostream>

#include "command_line.hpp"
#include "fit_app.hpp"

int main(int argc, char** argv) {
  try {
    return haptictwin::app::runFitApp(argc, argv, std::cout, std::cerr);
  } catch (const std::exception& e) {
    std::cerr << "haptictwin-fit: " << haptictwin::app::describeFailure(e) << "\n";
  }
  return 2;
}
