#include "haptictwin/io/session_summary.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <stdexcept>

#include "haptictwin/io/json.hpp"

namespace haptictwin {

SessionSummary::SessionSummary(const Twin& twin)
    : model_(&twin.getModel()),
      engine_(twin.getEngine().getName()),
      joints_(static_cast<size_t>(twin.getModel().getNumJoints())),
      refused_(twin.getNumRefusedSteps()),
      failed_engine_steps_(twin.getNumFailedSteps()),
      t_start_(twin.getTime()),
      t_end_(twin.getTime()) {
  for (size_t i = 0; i < joints_.size(); ++i) {
    joints_[i].q_min = joints_[i].q_max = twin.getQ()[static_cast<Eigen::Index>(i)];
  }
  try {
    felt_start_ = calcFeltMass(twin.getEngine());
    has_felt_start_ = true;
    felt_range_.add(felt_start_);
  } catch (const std::invalid_argument&) {
    // An engine without a usable mass matrix here (a test double): reported as not available.
  }
}

void SessionSummary::sampleFeltMass(const Twin& twin) {
  if (steps_ == 0 || steps_ % kFeltMassSampleSteps != 0) return;
  try {
    felt_range_.add(calcFeltMass(twin.getEngine()));
  } catch (const std::invalid_argument&) {
    // As in the constructor: no sample, never a NaN in the range.
  }
}

void SessionSummary::add(const Twin& twin) noexcept {
  ++steps_;
  t_end_ = twin.getTime();
  for (size_t i = 0; i < joints_.size(); ++i) {
    JointStats& s = joints_[i];
    const double q = twin.getQ()[static_cast<Eigen::Index>(i)];
    s.q_min = std::min(s.q_min, q);
    s.q_max = std::max(s.q_max, q);
    s.max_speed = std::max(s.max_speed, std::abs(twin.getQd()[static_cast<Eigen::Index>(i)]));
    const LimitState ls = twin.getLimitStates()[i];
    if (ls == LimitState::kAtLower) {
      if (s.steps_at_lower++ == 0) s.first_at_lower_s = t_end_;
    } else if (ls == LimitState::kAtUpper) {
      if (s.steps_at_upper++ == 0) s.first_at_upper_s = t_end_;
    }
  }
  refused_ = twin.getNumRefusedSteps();
  failed_engine_steps_ = twin.getNumFailedSteps();  // the steps that reported kEngineFailed
}

int SessionSummary::getFastestJoint() const {
  int best = 0;
  for (size_t i = 1; i < joints_.size(); ++i) {
    if (joints_[i].max_speed > joints_[static_cast<size_t>(best)].max_speed) {
      best = static_cast<int>(i);
    }
  }
  return best;
}

namespace {
const char* unitOf(const Joint& j) {
  return j.type == JointType::kPrismatic ? "m" : "rad";
}

// A felt mass (kg): the number, or "unbounded" for +infinity (a singular J_v); in JSON, where
// infinity is not a number, the string "unbounded".
void printMass(std::ostream& out, double kg, bool json) {
  if (std::isinf(kg)) {
    out << (json ? "\"unbounded\"" : "unbounded");
  } else {
    out << kg;
  }
}
// The felt mass along x, y, z of R, comma separated (kg).
void printAlong(std::ostream& out, const Eigen::Vector3d& along_kg, bool json) {
  for (int k = 0; k < 3; ++k) {
    if (k) out << ", ";
    printMass(out, along_kg[k], json);
  }
}
}  // namespace

void SessionSummary::printFeltMassText(std::ostream& out) const {
  out << "felt mass  ";
  if (!has_felt_start_) {
    out << "not available (the engine gave no usable mass matrix)\n";
    return;
  }
  const auto old = out.precision(3);
  printMass(out, felt_start_.min_kg, false);
  out << " to ";
  printMass(out, felt_start_.max_kg, false);
  out << " kg at the start pose (along x, y, z of R: ";
  printAlong(out, felt_start_.along_R_kg, false);
  out << " kg); ";
  printMass(out, felt_range_.min_kg, false);
  out << " to ";
  printMass(out, felt_range_.max_kg, false);
  out << " kg over the session (" << felt_range_.samples
      << " samples); translational, Lambda_v = (J_v H^-1 J_v^T)^-1\n";
  out.precision(old);
}

void SessionSummary::printText(std::ostream& out) const {
  const double sim = getSimulatedTime();
  out << "model      " << model_->getRobotName() << " (" << model_->getSource() << "), "
      << model_->getBaseLink() << " -> " << model_->getTipLink() << ", scale " << model_->getScale()
      << "\n";
  out << "engine     " << engine_ << "\n";
  out << "simulated  " << sim << " s in " << steps_ << " steps";
  if (wall_time_s_ > 0.0) {
    out << "; wall " << std::setprecision(4) << wall_time_s_ << " s, " << std::setprecision(6)
        << static_cast<double>(steps_) / wall_time_s_ << " steps/s (" << sim / wall_time_s_
        << "x real time)";
  }
  out << "\n";
  if (has_allocations_ && steps_ > 0) {
    out << "heap       " << static_cast<double>(allocations_) / static_cast<double>(steps_)
        << " heap allocations per step (neither engine allocates per step, so anything "
           "counted here is a regression)\n";
  }
  out << "refused    " << refused_ << " steps with invalid input; engine failures "
      << failed_engine_steps_;
  if (failed_engine_steps_ > 0) out << " (FAILED: steps the engine could not take, state held)";
  out << "\n";
  const int fastest = getFastestJoint();
  printFeltMassText(out);
  out << "max speed  " << joints_[static_cast<size_t>(fastest)].max_speed << " "
      << unitOf(model_->getJoint(fastest)) << "/s at " << model_->getJoint(fastest).name << "\n";
  out << "joints     (range visited; limits; max speed; time at limits)\n";
  for (size_t i = 0; i < joints_.size(); ++i) {
    const Joint& j = model_->getJoint(static_cast<int>(i));
    const JointStats& s = joints_[i];
    out << "  " << std::left << std::setw(24) << j.name << std::right << " [" << std::setw(9)
        << std::setprecision(4) << s.q_min << ", " << std::setw(9) << s.q_max << "] " << unitOf(j);
    if (j.hasPositionLimits()) {
      out << "  limits [" << j.lower << ", " << j.upper << "]";
    } else {
      out << "  continuous";
    }
    out << "  max " << s.max_speed << " " << unitOf(j) << "/s";
    if (s.steps_at_lower > 0) {
      out << "  LOWER " << s.steps_at_lower << " steps from t=" << s.first_at_lower_s << " s";
    }
    if (s.steps_at_upper > 0) {
      out << "  UPPER " << s.steps_at_upper << " steps from t=" << s.first_at_upper_s << " s";
    }
    out << "\n";
  }
  out << std::setprecision(6);
}

void SessionSummary::printJson(std::ostream& out) const {
  const auto str = quoteJson;
  out << std::setprecision(17) << "{\n";
  out << "  \"model\": " << str(model_->getRobotName()) << ",\n";
  out << "  \"source\": " << str(model_->getSource()) << ",\n";
  out << "  \"base_link\": " << str(model_->getBaseLink()) << ",\n";
  out << "  \"tip_link\": " << str(model_->getTipLink()) << ",\n";
  out << "  \"scale\": " << model_->getScale() << ",\n";
  out << "  \"engine\": " << str(engine_) << ",\n";
  out << "  \"steps\": " << steps_ << ",\n";
  out << "  \"simulated_time_s\": " << getSimulatedTime() << ",\n";
  out << "  \"wall_time_s\": " << wall_time_s_ << ",\n";
  out << "  \"steps_per_s\": "
      << (wall_time_s_ > 0 ? static_cast<double>(steps_) / wall_time_s_ : 0.0) << ",\n";
  if (has_allocations_ && steps_ > 0) {
    out << "  \"allocations_per_step\": "
        << static_cast<double>(allocations_) / static_cast<double>(steps_) << ",\n";
  }
  out << "  \"refused_steps\": " << refused_ << ",\n";
  out << "  \"engine_failures\": " << failed_engine_steps_ << ",\n";
  if (has_felt_start_) {
    out << "  \"felt_mass\": {\"start\": {\"min_kg\": ";
    printMass(out, felt_start_.min_kg, true);
    out << ", \"max_kg\": ";
    printMass(out, felt_start_.max_kg, true);
    out << ", \"along_R_kg\": [";
    printAlong(out, felt_start_.along_R_kg, true);
    out << "]}, \"session\": {\"min_kg\": ";
    printMass(out, felt_range_.min_kg, true);
    out << ", \"max_kg\": ";
    printMass(out, felt_range_.max_kg, true);
    out << ", \"samples\": " << felt_range_.samples << "}},\n";
  }
  out << "  \"joints\": [\n";
  for (size_t i = 0; i < joints_.size(); ++i) {
    const Joint& j = model_->getJoint(static_cast<int>(i));
    const JointStats& s = joints_[i];
    out << "    {\"name\": " << str(j.name) << ", \"type\": " << str(toString(j.type));
    if (j.hasPositionLimits()) {
      out << ", \"lower\": " << j.lower << ", \"upper\": " << j.upper;
    }
    out << ", \"q_min\": " << s.q_min << ", \"q_max\": " << s.q_max
        << ", \"max_speed\": " << s.max_speed << ", \"steps_at_lower\": " << s.steps_at_lower
        << ", \"steps_at_upper\": " << s.steps_at_upper
        << ", \"first_at_lower_s\": " << s.first_at_lower_s
        << ", \"first_at_upper_s\": " << s.first_at_upper_s << "}"
        << (i + 1 < joints_.size() ? "," : "") << "\n";
  }
  out << "  ]\n}\n";
}

}  // namespace haptictwin
