// Shared helpers for the tests of the tools' common code (haptictwin_app_common): what a parse of
// the options throws.
#pragma once

#include <sstream>
#include <string>
#include <vector>

#include "command_line.hpp"
#include "node_app.hpp"
#include "test_support.hpp"

namespace haptictwin::test {

/// What `parse` throws as a CommandLineError ("" when nothing); another exception fails.
template <class F>
std::string commandLineError(F parse) {
  try {
    parse();
  } catch (const app::CommandLineError& e) {
    return e.what();
  }
  return "";
}

/// What haptictwin-node's parse (parseNodeOptions) of `args` throws ("" when nothing).
inline std::string nodeErrorFor(const std::vector<std::string>& args) {
  const std::vector<const char*> argv = argvOf(args);
  return commandLineError([&] {
    app::NodeOptions o;
    std::ostringstream out;
    app::parseNodeOptions(static_cast<int>(argv.size()), argv.data(), o, out);
  });
}

}  // namespace haptictwin::test
