// Files a tool writes from one output stem, with a JSON sidecar published last as the completion
// marker (haptictwin-program, haptictwin-fit): all are checked before any work and staged;
// nothing is published unless every one is complete.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "batch_outputs.hpp"

namespace haptictwin::app {

/// One output: its path, its role in the sidecar ("csv", "png", ...) and its bytes.
struct OutputFile {
  std::string role, path, bytes;
};

/// Before any work: removes dead staging files of every output (saying so on `log`, prefixed
/// with `tool`), refuses (std::invalid_argument naming both, and the option that gave the input)
/// an output that is an input of `inputs` (also under another name) or another output, and a
/// target that is not a regular file (std::runtime_error), then creates the missing directories.
void checkStemOutputs(const std::vector<OutputFile>& files, const std::string& sidecar,
                      const InputIndex& inputs, std::ostream& log, const char* tool);

/// What `write` writes, as bytes (an output's content before it is staged).
std::string toText(const std::function<void(std::ostream&)>& write);

/// Stages every file of `data` and `sidecar_bytes`, then publishes them with the sidecar last
/// (publishWithMarkerLast). On any failure nothing new is published and no staging file stays.
void publishStemOutputs(const std::vector<OutputFile>& data, const std::string& sidecar,
                        const std::string& sidecar_bytes);

}  // namespace haptictwin::app
