#include "program_sidecar.hpp"

#include "haptictwin/util/sha256.hpp"
#include "sidecar.hpp"

namespace haptictwin::app {

namespace {

// What the acceleration check bounds (docs/program.md, "The check"), for whoever reads the
// sidecar without the docs.
constexpr const char* kAccelerationModel =
    "position-only points: the controller's reference velocity steps at each waypoint within "
    "one control cycle; max_acceleration bounds each step over the mean of the two adjacent "
    "durations (a parabolic blend over the half-segments), not the acceleration commanded";

Json toJson(const LimitExcess& e) {
  return {{"count", e.count},
          {"worst_ratio", e.worst_ratio},
          {"worst_value", e.worst_value},
          {"index", e.worst_index},
          {"source_time_s", e.worst_source_time_s},
          {"source_line", e.worst_source_line}};
}

}  // namespace

Json toJson(const std::vector<JointLimitCheck>& check) {
  Json j = Json::object();
  for (const JointLimitCheck& c : check) {
    j[c.joint] = {{"velocity", toJson(c.velocity)}, {"acceleration", toJson(c.acceleration)}};
  }
  return j;
}

Json programSidecarJson(const ProgramRecord& r, const std::vector<ProgramFile>& outputs) {
  Sidecar s;
  setModelSource(s, r.model_options);
  Json limits = Json::object();
  for (const ProgramJointLimit& l : r.limits) {
    limits[l.joint] = {{"max_velocity", l.max_velocity},
                       {"velocity_source", l.velocity_source},
                       {"max_acceleration", l.max_acceleration},
                       {"acceleration_source", l.acceleration_source},
                       {"note", l.note}};
  }
  Json files = Json::object();
  for (const ProgramFile& f : outputs) {
    files[f.role] = {{"path", f.path}, {"sha256", sha256Hex(f.bytes)}};
  }
  const JointProgram& after = r.retimed.program;
  return {{"tool", "haptictwin-program"},
          {"version", HAPTICTWIN_VERSION},
          {"source", {{"path", r.input}, {"sha256", r.input_sha256}, {"rows", r.rows}}},
          {"model",
           {{"model_file", s.model_file},
            {"model_sha256", s.model_sha256},
            {"from", r.model_origin},
            {"base", r.base},
            {"tip", r.tip},
            {"scale", r.scale}}},
          {"limits", limits},
          {"velocity_scale", r.velocity_scale},
          {"acceleration_scale", r.acceleration_scale},
          {"joint_names", after.joint_names},
          {"tolerance", r.tolerance},
          {"start_time_s", r.start_time_s},
          {"waypoints", after.numPoints()},
          {"duration_before_s", r.retimed.duration_before_s},
          {"duration_after_s", r.retimed.duration_after_s},
          {"acceleration_model", kAccelerationModel},
          {"segments_retimed", r.retimed.numRetimedSegments()},
          {"segment_factor", r.retimed.segment_factor},
          {"check_before", toJson(r.check_before)},
          {"check_after", toJson(r.check_after)},
          {"outputs", files}};
}

}  // namespace haptictwin::app
