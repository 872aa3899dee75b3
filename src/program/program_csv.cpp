#include "haptictwin/program/program_csv.hpp"

#include <stdexcept>

#include "haptictwin/io/number_text.hpp"

namespace haptictwin {

void writeProgramCsv(std::ostream& out, const JointProgram& program) {
  const std::size_t n = program.numJoints(), points = program.numPoints();
  if (program.q.size() != points * n || program.source_time_s.size() != points) {
    throw std::logic_error("writeProgramCsv: the program's q and source_time_s do not hold " +
                           std::to_string(points) + " points of " + std::to_string(n) + " joints");
  }
  out << "time_s";
  for (const std::string& name : program.joint_names) out << ",q_" << name;
  out << ",source_time_s\n";
  for (std::size_t k = 0; k < points; ++k) {
    out << shortestText(program.time_s(k));
    for (std::size_t j = 0; j < n; ++j) out << ',' << shortestText(program.at(k, j));
    out << ',' << shortestText(program.source_time_s[k]) << '\n';
  }
}

}  // namespace haptictwin
