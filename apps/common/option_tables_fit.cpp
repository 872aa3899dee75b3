#include "option_tables_fit.hpp"

#include "haptictwin/errors.hpp"
#include "haptictwin/io/quote_input.hpp"

namespace haptictwin::app {

RobotModel loadHapticRobotOption(const HapticRobotSpec& spec) {
  // The model alone first, so that a bad link is blamed on the link's option, not the model's.
  try {
    if (!spec.base_link.empty() || !spec.flange_link.empty()) {
      loadHapticRobotModel(HapticRobotSpec{spec.model, "", ""});
    }
  } catch (const ModelError& e) {
    throw ModelError(std::string("--haptic-robot: ") + e.what());
  }
  try {
    return loadHapticRobotModel(spec);
  } catch (const ModelError& e) {
    std::string given;
    if (!spec.base_link.empty()) given = "--haptic-robot-base-link " + quoteInput(spec.base_link);
    if (!spec.flange_link.empty()) {
      given += (given.empty() ? "" : ", ") + std::string("--haptic-robot-flange-link ") +
               quoteInput(spec.flange_link);
    }
    throw ModelError((given.empty() ? std::string("--haptic-robot") : given) + ": " + e.what());
  }
}

const OptionTable<HapticRobotSpec>& hapticRobotSpecTable() {
  using H = HapticRobotSpec;
  static const OptionTable<H> table = {
      pathOrNameEntry<H>("haptic-robot", HT_MEMBER(H, model),
                         "the haptic robot: a built-in model's name (see --list-models) or a "
                         "URDF file"),
      pathOrNameEntry<H>("haptic-robot-base-link", HT_MEMBER(H, base_link),
                         "base link (frame H) of the haptic robot's model; default: the model's"),
      pathOrNameEntry<H>("haptic-robot-flange-link", HT_MEMBER(H, flange_link),
                         "flange link (frame F) of the haptic robot's model; default: the model's"),
  };
  return table;
}

const OptionTable<IkSettings>& ikSettingsTable() {
  using I = IkSettings;
  static const OptionTable<I> table = [] {
    OptionEntry<I> tolerance = numberEntry<I>(
        "ik-tolerance", HT_MEMBER(I, tolerance_m), "m and rad",
        "an IK solution must reproduce the flange pose to this (position in m, rotation in rad)");
    tolerance.set = [r = tolerance.range](I& s, const std::string& t) {
      s.tolerance_m = s.tolerance_rad = parseNumberOption(t, r);
    };
    return OptionTable<I>{
        tolerance,
        numberEntry<I>("ik-joint-margin", HT_MEMBER(I, joint_margin), "rad or m",
                       "a solution must stay this far inside every joint limit of the haptic "
                       "robot"),
        numberEntry<I>("ik-max-condition", HT_MEMBER(I, max_condition_number), kDimensionless,
                       "largest condition number of the haptic robot's Jacobian (translation "
                       "divided by its reach) at a solution: the margin to its singularities"),
        countEntry<I>("ik-starts", HT_MEMBER(I, starts), kDimensionless,
                      "IK starts per pose (the seed, then fixed spread ones)", 1, 10000),
        countEntry<I>("ik-max-iterations", HT_MEMBER(I, max_iterations), kDimensionless,
                      "iterations of the Levenberg-Marquardt solver per start", 1, 100000),
    };
  }();
  return table;
}

}  // namespace haptictwin::app
