// libFuzzer target: the URDF loader (loadRobotModelFromString) on arbitrary text, through the
// default chain or through a ChainSpec taken from the input. An input whose first line is
//   <!--chain|BASE|TIP|SCALE-->
// (an XML comment, so the rest keeps its line numbers; SCALE optional, default 1) loads the chain
// BASE -> TIP at SCALE; any other input loads the default chain. A ModelError with a clean message
// is a pass; a crash, hang, other exception, bad message, or a model that loads but is unusable
// (empty range, non-finite pose) is a finding.
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_support.hpp"
#include "haptictwin/errors.hpp"
#include "haptictwin/model/urdf_loader.hpp"

namespace {

using haptictwin::ChainSpec;
using haptictwin::fuzz::finding;

constexpr std::string_view kChainPrefix = "<!--chain|";

ChainSpec chainFromInput(std::string_view text) {
  ChainSpec spec;
  if (text.substr(0, kChainPrefix.size()) != kChainPrefix) return spec;
  std::string_view line = text.substr(kChainPrefix.size());
  line = line.substr(0, line.find('\n'));
  if (const auto end = line.find("-->"); end != std::string_view::npos) line = line.substr(0, end);
  const auto bar1 = line.find('|');
  spec.base_link = std::string(line.substr(0, bar1));
  if (bar1 == std::string_view::npos) return spec;
  line = line.substr(bar1 + 1);
  const auto bar2 = line.find('|');
  spec.tip_link = std::string(line.substr(0, bar2));
  if (bar2 == std::string_view::npos) return spec;
  const std::string_view scale = line.substr(bar2 + 1);
  std::from_chars(scale.data(), scale.data() + scale.size(), spec.scale);
  return spec;
}

bool isFinite(const Eigen::Isometry3d& X) {
  return X.matrix().allFinite();
}

// What a loaded model must satisfy: every limited joint has a finite, non-empty range, and the
// end-effector pose is finite at the default configuration and with every joint at each limit.
void checkModel(const haptictwin::RobotModel& model) {
  Eigen::VectorXd q = model.getDefaultConfiguration();
  if (!q.allFinite()) finding("the default configuration is not finite");
  if (!isFinite(model.calcX_RE(q))) finding("X_RE at the default configuration is not finite");
  for (int i = 0; i < model.getNumJoints(); ++i) {
    const haptictwin::Joint& j = model.getJoint(i);
    if (!j.axis.allFinite() || !isFinite(j.X_PJ)) finding("joint '" + j.name + "': non-finite");
    if (!j.hasPositionLimits()) continue;
    if (!std::isfinite(j.lower) || !std::isfinite(j.upper) || !(j.lower < j.upper)) {
      finding("joint '" + j.name + "' loaded with the range [" + std::to_string(j.lower) + ", " +
              std::to_string(j.upper) + "]: locked or unbounded, not refused");
    }
    for (const double limit : {j.lower, j.upper}) {
      Eigen::VectorXd at_limit = q;
      at_limit[i] = limit;
      if (!isFinite(model.calcX_RE(at_limit))) {
        finding("X_RE not finite with joint '" + j.name + "' at its limit");
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const ChainSpec spec = chainFromInput(text);
  try {
    checkModel(haptictwin::loadRobotModelFromString(text, "fuzz.urdf", spec));
  } catch (const haptictwin::ModelError& e) {
    haptictwin::fuzz::checkMessage(e.what());
  }
  return 0;
}
