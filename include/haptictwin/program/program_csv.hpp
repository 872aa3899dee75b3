// The program CSV: one row per waypoint, `time_s` (the program's time, s: its ns as a double,
// shortest round trip), `q_<joint>` per joint (rad or m, shortest round trip), `source_time_s`
// (the waypoint's time in the recording, s). readJointSamples() reads it back, so a program can
// be the input of another (docs/program.md, "Outputs").
#pragma once

#include <ostream>

#include "haptictwin/program/joint_program.hpp"

namespace haptictwin {

void writeProgramCsv(std::ostream& out, const JointProgram& program);

}  // namespace haptictwin
