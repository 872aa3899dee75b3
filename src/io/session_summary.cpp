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
  if (has_contact_) {
    const ContactReport& c = twin.getEngine().getContactReport();
    if (c.count > 0 && contact_.steps_in_contact++ == 0) contact_.first_contact_s = t_end_;
    contact_.max_penetration_m = std::max(contact_.max_penetration_m, c.max_penetration_m);
    contact_.max_normal_force_N = std::max(contact_.max_normal_force_N, c.normal_force_N);
  }
}

Json toJson(const ContactParameters& p) {
  return {{"stiffness_Npm3", p.stiffness_Npm3},
          {"dissipation_spm", p.dissipation_spm},
          {"mu_static", p.mu_static},
          {"mu_dynamic", p.mu_dynamic},
          {"mu_viscous_spm", p.mu_viscous_spm},
          {"transition_velocity_mps", p.transition_velocity_mps},
          {"mesh_resolution_m", p.mesh_resolution_m},
          {"self_collision", p.self_collision}};
}

void SessionSummary::setContact(const ContactModel& contact) {
  has_contact_ = true;
  scene_file_ = contact.scene.source;
  scene_sha256_ = contact.scene.sha256;
  contact_params_ = contact.params;
}

void SessionSummary::printContactText(std::ostream& out) const {
  if (!has_contact_) return;
  out << "contact    " << contact_.steps_in_contact << " of " << steps_ << " steps in contact";
  if (contact_.first_contact_s >= 0.0) {
    out << " from t=" << contact_.first_contact_s << " s; max penetration "
        << contact_.max_penetration_m * 1e3 << " mm, max normal force "
        << contact_.max_normal_force_N << " N";
  }
  out << " (scene " << (scene_file_.empty() ? "none, self-collision" : scene_file_) << ")\n";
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
constexpr const char* kUnbounded = "unbounded";

// A felt mass (kg): the number, or "unbounded" for +infinity (a singular J_v).
void printMass(std::ostream& out, double kg) {
  if (std::isinf(kg)) {
    out << kUnbounded;
  } else {
    out << kg;
  }
}
// The felt mass along x, y, z of R, comma separated (kg).
void printAlong(std::ostream& out, const Eigen::Vector3d& along_kg) {
  for (int k = 0; k < 3; ++k) {
    if (k) out << ", ";
    printMass(out, along_kg[k]);
  }
}
// In JSON, where infinity is not a number (nlohmann would write null), the string "unbounded":
// a reader can tell a singular pose from a missing value.
Json massJson(double kg) {
  if (std::isinf(kg)) return kUnbounded;
  return kg;
}
}  // namespace

void SessionSummary::printFeltMassText(std::ostream& out) const {
  out << "felt mass  ";
  if (!has_felt_start_) {
    out << "not available (the engine gave no usable mass matrix)\n";
    return;
  }
  const auto old = out.precision(3);
  printMass(out, felt_start_.min_kg);
  out << " to ";
  printMass(out, felt_start_.max_kg);
  out << " kg at the start pose (along x, y, z of R: ";
  printAlong(out, felt_start_.along_R_kg);
  out << " kg); ";
  printMass(out, felt_range_.min_kg);
  out << " to ";
  printMass(out, felt_range_.max_kg);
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
  printAllocationText(out);
  out << "refused    " << refused_ << " steps with invalid input; engine failures "
      << failed_engine_steps_;
  if (failed_engine_steps_ > 0) out << " (FAILED: steps the engine could not take, state held)";
  out << "\n";
  const int fastest = getFastestJoint();
  printFeltMassText(out);
  printContactText(out);
  out << "max speed  " << joints_[static_cast<size_t>(fastest)].max_speed << " "
      << velocityUnit(model_->getJoint(fastest).type) << " at " << model_->getJoint(fastest).name
      << "\n";
  out << "joints     (range visited; limits; max speed; time at limits)\n";
  for (size_t i = 0; i < joints_.size(); ++i) {
    const Joint& j = model_->getJoint(static_cast<int>(i));
    const JointStats& s = joints_[i];
    out << "  " << std::left << std::setw(24) << j.name << std::right << " [" << std::setw(9)
        << std::setprecision(4) << s.q_min << ", " << std::setw(9) << s.q_max << "] "
        << positionUnit(j.type);
    if (j.hasPositionLimits()) {
      out << "  limits [" << j.lower << ", " << j.upper << "]";
    } else {
      out << "  continuous";
    }
    out << "  max " << s.max_speed << " " << velocityUnit(j.type);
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

std::string SessionSummary::getAllocationsNotMeasured() const {
  if (hasAllocationsPerStep()) return "";
  return has_allocations_ ? "no steps" : kAllocationsNotCounted;
}

void SessionSummary::printAllocationText(std::ostream& out) const {
  if (hasAllocationsPerStep()) {
    out << "heap       " << getAllocationsPerStep() << " heap allocations per step "
        << (has_contact_ ? "(Simbody's contact tracking allocates per step, about 30 to 40 with a "
                           "scene: docs/contact.md, \"Cost\")\n"
                         : "(neither engine allocates per step, so anything counted here is a "
                           "regression)\n");
  } else {
    out << "heap       allocations per step not measured: " << getAllocationsNotMeasured() << "\n";
  }
}

Json SessionSummary::toJson() const {
  Json j = {{"model", model_->getRobotName()},
            {"source", model_->getSource()},
            {"base_link", model_->getBaseLink()},
            {"tip_link", model_->getTipLink()},
            {"scale", model_->getScale()},
            {"engine", engine_},
            {"steps", steps_},
            {"simulated_time_s", getSimulatedTime()},
            {"wall_time_s", wall_time_s_},
            {"steps_per_s", wall_time_s_ > 0 ? static_cast<double>(steps_) / wall_time_s_ : 0.0}};
  if (hasAllocationsPerStep()) {
    j["allocations_per_step"] = getAllocationsPerStep();
  } else {
    j["allocations_per_step"] = nullptr;
    j["allocations_not_measured"] = getAllocationsNotMeasured();
  }
  j["refused_steps"] = refused_;
  j["engine_failures"] = failed_engine_steps_;
  if (has_felt_start_) {
    const FeltMass& m = felt_start_;
    j["felt_mass"] = {
        {"start",
         {{"min_kg", massJson(m.min_kg)},
          {"max_kg", massJson(m.max_kg)},
          {"along_R_kg",
           {massJson(m.along_R_kg[0]), massJson(m.along_R_kg[1]), massJson(m.along_R_kg[2])}}}},
        {"session",
         {{"min_kg", massJson(felt_range_.min_kg)},
          {"max_kg", massJson(felt_range_.max_kg)},
          {"samples", felt_range_.samples}}}};
  }
  if (has_contact_) {
    j["contact"] = {{"scene_file", scene_file_},
                    {"scene_sha256", scene_sha256_},
                    {"parameters", haptictwin::toJson(contact_params_)},
                    {"steps_in_contact", contact_.steps_in_contact},
                    {"max_penetration_m", contact_.max_penetration_m},
                    {"max_normal_force_N", contact_.max_normal_force_N},
                    {"first_contact_s", contact_.first_contact_s}};
  }
  Json& joints = j["joints"] = Json::array();
  for (size_t i = 0; i < joints_.size(); ++i) {
    const Joint& joint = model_->getJoint(static_cast<int>(i));
    const JointStats& s = joints_[i];
    Json o = {{"name", joint.name}, {"type", toString(joint.type)}};
    if (joint.hasPositionLimits()) {
      o["lower"] = joint.lower;
      o["upper"] = joint.upper;
    }
    o.update({{"q_min", s.q_min},
              {"q_max", s.q_max},
              {"max_speed", s.max_speed},
              {"steps_at_lower", s.steps_at_lower},
              {"steps_at_upper", s.steps_at_upper},
              {"first_at_lower_s", s.first_at_lower_s},
              {"first_at_upper_s", s.first_at_upper_s}});
    joints.push_back(std::move(o));
  }
  return j;
}

void SessionSummary::printJson(std::ostream& out) const {
  writeJson(out, toJson());
}

}  // namespace haptictwin
