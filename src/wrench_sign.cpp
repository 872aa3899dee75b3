#include "haptictwin/wrench_sign.hpp"

#include <stdexcept>

#include "haptictwin/io/quote_input.hpp"

namespace haptictwin {

const char* toString(SensorReports reports) {
  return reports == SensorReports::kReaction ? "reaction" : "applied";
}

SensorReports parseSensorReports(const std::string& text, const std::string& what) {
  if (text == "applied") return SensorReports::kApplied;
  if (text == "reaction") return SensorReports::kReaction;
  throw std::invalid_argument((what.empty() ? "" : what + ": ") + quoteInput(text) +
                              " (known: applied, the wrench the operator applies to the handle; "
                              "reaction, its negative; docs/node.md \"Wrench sign\")");
}

}  // namespace haptictwin
