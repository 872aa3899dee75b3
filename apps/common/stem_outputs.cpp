#include "stem_outputs.hpp"

#include <memory>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "haptictwin/io/atomic_file.hpp"
#include "haptictwin/io/quote_input.hpp"

namespace haptictwin::app {

std::string toText(const std::function<void(std::ostream&)>& write) {
  std::ostringstream s;
  write(s);
  return s.str();
}

void checkStemOutputs(const std::vector<OutputFile>& files, const std::string& sidecar,
                      const InputIndex& inputs, std::ostream& log, const char* tool) {
  std::vector<std::string> outputs;
  for (const OutputFile& f : files) outputs.push_back(f.path);
  outputs.push_back(sidecar);
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    for (const std::string& gone : removeDeadPartials(outputs[i])) {
      log << tool << ": removed " << gone << ", left by a process that is no longer running\n";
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

void publishStemOutputs(const std::vector<OutputFile>& data, const std::string& sidecar,
                        const std::string& sidecar_bytes) {
  std::vector<std::unique_ptr<StagedFile>> staged;
  std::vector<StagedFile*> order;
  for (const OutputFile& f : data) {
    staged.push_back(std::make_unique<StagedFile>(f.path));
    staged.back()->stream() << f.bytes;
    order.push_back(staged.back().get());
  }
  StagedFile marker(sidecar);
  marker.stream() << sidecar_bytes;
  publishWithMarkerLast(order, marker);
}

}  // namespace haptictwin::app
