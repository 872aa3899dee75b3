#include "program_outputs.hpp"

#include <memory>
#include <ostream>
#include <stdexcept>

#include "haptictwin/io/atomic_file.hpp"
#include "haptictwin/io/quote_input.hpp"

namespace haptictwin::app {

std::string programSidecarPath(const std::string& stem) {
  return stem + ".json";
}

std::vector<ProgramFile> programOutputFiles(const std::string& stem, bool plot) {
  std::vector<ProgramFile> files = {{"csv", stem + ".csv", ""},
                                    {"yaml", stem + ".yaml", ""},
                                    {"goal_yaml", stem + ".goal.yaml", ""}};
  if (plot) {
    files.push_back({"png", stem + ".png", ""});
    files.push_back({"png_gp", stem + ".png.gp", ""});
    files.push_back({"png_dat", stem + ".png.dat", ""});
  }
  return files;
}

}  // namespace haptictwin::app
