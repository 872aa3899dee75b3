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

void checkProgramOutputs(const std::vector<ProgramFile>& files, const std::string& sidecar,
                         const InputIndex& inputs, std::ostream& log) {
  std::vector<std::string> outputs;
  for (const ProgramFile& f : files) outputs.push_back(f.path);
  outputs.push_back(sidecar);
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    for (const std::string& gone : removeDeadPartials(outputs[i])) {
      log << "haptictwin-program: removed " << gone
          << ", left by a process that is no longer running\n";
    }
    if (const InputIndex::Input* in = inputs.find(outputs[i])) {
      throw std::invalid_argument(shownPath(outputs[i]) + " is the " + in->role + " (" + in->where +
                                  " " + shownPath(in->path) +
                                  "): writing it would destroy that input; choose another -o");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (normalisedOutputPath(outputs[i]) == normalisedOutputPath(outputs[j])) {
        throw std::invalid_argument(shownPath(outputs[i]) + " and " + shownPath(outputs[j]) +
                                    " are the same file: choose another -o");
      }
    }
    checkOutputTarget(outputs[i]);
  }
  for (const std::string& output : outputs) createOutputDirectory(output);  // all checks passed
}

void publishProgramOutputs(const std::vector<ProgramFile>& data, const std::string& sidecar,
                           const std::string& sidecar_bytes) {
  std::vector<std::unique_ptr<StagedFile>> staged;
  std::vector<StagedFile*> order;
  for (const ProgramFile& f : data) {
    staged.push_back(std::make_unique<StagedFile>(f.path));
    staged.back()->stream() << f.bytes;
    order.push_back(staged.back().get());
  }
  StagedFile marker(sidecar);
  marker.stream() << sidecar_bytes;
  publishWithMarkerLast(order, marker);
}

}  // namespace haptictwin::app
