// The JSON sidecar of a robot program (<stem>.json, docs/program.md "Sidecar"): the source CSV and
// its sha256, the model, the limits used, the tolerance, the start time, the durations, the
// retiming factor of every segment, the checks before and after, and every output's sha256. It
// is published last: a program whose files match their sha256s here is complete.
#pragma once

#include <string>
#include <vector>

#include "app_options.hpp"
#include "haptictwin/io/json.hpp"
#include "haptictwin/program/limit_check.hpp"
#include "haptictwin/program/retiming.hpp"
#include "program_outputs.hpp"

namespace haptictwin::app {

/// What a run of haptictwin-program made, as the sidecar and the report show it.
struct ProgramRecord {
  std::string input, input_sha256;
  std::size_t rows = 0;
  ModelOptions model_options;  ///< as loaded (given, or from the session's JSON)
  std::string model_origin;    ///< "--model/--urdf" or the session's JSON
  std::string base, tip;
  double scale = 1.0;
  std::vector<ProgramJointLimit> limits;
  double velocity_scale = 1.0, acceleration_scale = 1.0;
  double tolerance = 0.0;     ///< rad or m
  double start_time_s = 0.0;  ///< s
  JointProgram before;        ///< the waypoints at the recording's times
  RetimedProgram retimed;
  std::vector<JointLimitCheck> check_before, check_after;
};

/// The sidecar object; `outputs` with their bytes (each one's sha256 is recorded).
Json programSidecarJson(const ProgramRecord& r, const std::vector<ProgramFile>& outputs);

/// A limit check as JSON: per joint, velocity and acceleration {count, worst_ratio, worst_value,
/// index, source_time_s, source_line}.
Json toJson(const std::vector<JointLimitCheck>& check);

}  // namespace haptictwin::app
