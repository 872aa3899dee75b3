// Statistics of a twin session, accumulated step by step without allocating: which joints hit
// which limits and when, joint ranges and speeds, refused inputs; and the felt translational mass
// at the start pose and over the session (felt_mass.hpp), sampled outside the per-step path.
// Printed by the apps and written as JSON next to trajectory files.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "haptictwin/felt_mass.hpp"
#include "haptictwin/io/json.hpp"
#include "haptictwin/twin.hpp"

namespace haptictwin {

struct JointStats {
  double q_min = 0.0, q_max = 0.0;   ///< visited range (rad or m)
  double max_speed = 0.0;            ///< max |qd| (rad/s or m/s)
  std::uint64_t steps_at_lower = 0;  ///< steps ending at the lower limit
  std::uint64_t steps_at_upper = 0;  ///< steps ending at the upper limit
  double first_at_lower_s = -1.0;    ///< time of the first step at the lower limit, -1: never
  double first_at_upper_s = -1.0;
};

/// Contact with the work cell over a session (docs/contact.md), from the engine's ContactReport
/// after each step.
struct ContactStats {
  std::uint64_t steps_in_contact = 0;  ///< steps ending with at least one contact
  double max_penetration_m = 0.0;      ///< deepest penetration after any step (m)
  double max_normal_force_N = 0.0;     ///< largest total normal force after any step (N)
  double first_contact_s = -1.0;       ///< time of the first step in contact (s), -1: never
};

/// The contact law as summaries and sidecars record it: every field by its C++ name (units in
/// the names: stiffness_Npm3, ...), self_collision included.
Json toJson(const ContactParameters& p);

class SessionSummary {
 public:
  /// The offline tools sample the felt mass every this many steps (sampleFeltMass): at 1 kHz
  /// ten samples per second of twin time, about 8 us each on the Panda, 1.3 % of the stepping
  /// (docs/limits.md).
  static constexpr std::uint64_t kFeltMassSampleSteps = 100;

  /// Starts the statistics at the twin's current state, including the felt mass there (not
  /// real-time: allocates).
  explicit SessionSummary(const Twin& twin);

  /// Adds the state after one twin step. Never allocates or throws; does not sample the felt
  /// mass (the node calls it in its real-time cycle).
  void add(const Twin& twin) noexcept;

  /// After add(): samples the felt mass at the twin's state when the steps added so far are a
  /// multiple of kFeltMassSampleSteps, else does nothing. Not real-time: a sample allocates.
  void sampleFeltMass(const Twin& twin);
  /// Takes in felt-mass samples taken elsewhere (the node's writer thread, from recorded
  /// states).
  void mergeFeltMass(const FeltMassRange& range) { felt_range_.merge(range); }

  /// The twin touches `contact` (the ContactModel its engine was built with): from now on add()
  /// takes the contact figures, and toJson() and printText() report them with the scene (its
  /// file and sha256) and the contact parameters. Not real-time: call before the session.
  void setContact(const ContactModel& contact);
  bool hasContact() const { return has_contact_; }
  const ContactStats& getContactStats() const { return contact_; }
  /// Its "contact" line alone: steps in contact, first contact, max penetration and force.
  void printContactText(std::ostream& out) const;

  /// Sets the wall-clock time spent stepping (s), for the steps/s figure.
  void setWallTime(double seconds) { wall_time_s_ = seconds; }
  /// Sets the heap allocations counted around the steps, on the thread that took them (for the
  /// per-step figure, "allocations_per_step").
  void setAllocations(std::uint64_t count) {
    allocations_ = count;
    has_allocations_ = true;
  }
  /// Without setAllocations, "allocations_per_step" is null and "allocations_not_measured" says
  /// this (a library user who did not count; every tool counts).
  static constexpr const char* kAllocationsNotCounted = "not counted by the tool that stepped";
  /// The allocations per step, when counted over at least one step.
  bool hasAllocationsPerStep() const { return has_allocations_ && steps_ > 0; }
  double getAllocationsPerStep() const {
    return hasAllocationsPerStep() ? static_cast<double>(allocations_) / static_cast<double>(steps_)
                                   : 0.0;
  }
  /// Why there is no per-step figure ("" when there is one).
  std::string getAllocationsNotMeasured() const;

  std::uint64_t getNumSteps() const { return steps_; }
  double getSimulatedTime() const { return t_end_ - t_start_; }
  double getWallTime() const { return wall_time_s_; }
  const std::vector<JointStats>& getJointStats() const { return joints_; }
  std::uint64_t getNumRefusedSteps() const { return refused_; }
  /// Steps the engine failed (StepStatus::kEngineFailed, "engine_failures"); a run with any
  /// is not a good run.
  std::uint64_t getNumFailedEngineSteps() const { return failed_engine_steps_; }
  /// The felt mass at the start pose; meaningful when hasStartFeltMass().
  const FeltMass& getStartFeltMass() const { return felt_start_; }
  bool hasStartFeltMass() const { return has_felt_start_; }
  /// min of min_kg and max of max_kg over the start pose and every sample (kg).
  const FeltMassRange& getFeltMassRange() const { return felt_range_; }
  /// Index of the joint with the highest max_speed.
  int getFastestJoint() const;

  /// Human-readable report.
  void printText(std::ostream& out) const;
  /// Its "felt mass" line alone (for tools that print their own report, like the node).
  void printFeltMassText(std::ostream& out) const;
  /// Its "heap" line alone: allocations per step, or why they were not measured.
  void printAllocationText(std::ostream& out) const;
  /// The same as a JSON object (keys and units in docs/csv-schema.md; an infinite felt mass is
  /// the string "unbounded"). Not real-time: allocates.
  Json toJson() const;
  /// toJson() written by writeJson().
  void printJson(std::ostream& out) const;

 private:
  const RobotModel* model_;
  std::string engine_;
  std::vector<JointStats> joints_;
  std::uint64_t steps_ = 0, refused_ = 0, failed_engine_steps_ = 0;
  double t_start_ = 0.0, t_end_ = 0.0, wall_time_s_ = 0.0;
  std::uint64_t allocations_ = 0;
  bool has_allocations_ = false;
  FeltMass felt_start_;
  bool has_felt_start_ = false;
  FeltMassRange felt_range_;
  bool has_contact_ = false;
  std::string scene_file_, scene_sha256_;
  ContactParameters contact_params_;
  ContactStats contact_;
};

}  // namespace haptictwin
