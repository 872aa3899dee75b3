#include "haptictwin/program/joint_samples.hpp"

#include <map>
#include <stdexcept>

#include "haptictwin/io/closest_names.hpp"
#include "haptictwin/io/csv_cells.hpp"
#include "haptictwin/io/number_text.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/io/text_lines.hpp"

namespace haptictwin {
namespace {

constexpr const char* kTimeColumn = "time_s";
constexpr const char* kJointPrefix = "q_";

std::string listed(const std::vector<std::string>& names, const std::string& prefix) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + prefix + n;
  return out;
}

// The column of time_s and of q_<joint> for every joint of the model, from the header line.
struct SampleColumns {
  std::size_t fields = 0;
  std::size_t time = 0;
  std::vector<std::size_t> joint;  // chain order
};

SampleColumns readHeader(const TextLineReader& reader, const std::string& line,
                         const RobotModel& model, const std::vector<std::string>& joints) {
  const std::string where = reader.where();
  const std::string model_name = quoteInput(model.getRobotName()) + " (" +
                                 shownPath(model.getSource()) +
                                 "; its joints: " + listed(joints, kJointPrefix) + ")";
  SampleColumns cols;
  cols.fields = countCsvFields(line);
  const std::vector<std::string> header = splitCsvCells(line, cols.fields);
  std::map<std::string, std::size_t> read;  // the columns this reader takes, and where
  for (std::size_t c = 0; c < header.size(); ++c) {
    const std::string& name = header[c];
    const bool is_joint = name.compare(0, 2, kJointPrefix) == 0;
    if (name != kTimeColumn && !is_joint) continue;  // another app's column: ignored
    if (is_joint && model.findJointIndex(name.substr(2)) == std::nullopt) {
      const std::string hint = didYouMean(name.substr(2), joints, kJointPrefix);
      throw std::runtime_error(where + "column " + std::to_string(c + 1) + ": " + quoteInput(name) +
                               " is not a joint of " + model_name +
                               (hint.empty() ? "" : "; " + hint) +
                               ": record the session with this model, or load the model it was "
                               "recorded with");
    }
    const auto [it, inserted] = read.emplace(name, c);
    if (!inserted) {
      throw std::runtime_error(where + "column " + quoteInput(name) + " is repeated (columns " +
                               std::to_string(it->second + 1) + " and " + std::to_string(c + 1) +
                               ")");
    }
  }
  const auto time = read.find(kTimeColumn);
  if (time == read.end()) {
    throw std::runtime_error(where +
                             "no column 'time_s' (s): the header of a session CSV starts "
                             "time_s,q_<joint>,... (docs/csv-schema.md)");
  }
  cols.time = time->second;
  for (const std::string& j : joints) {
    const auto it = read.find(kJointPrefix + j);
    if (it == read.end()) {
      throw std::runtime_error(where + "no column 'q_" + j + "' for joint " + quoteInput(j) +
                               " of model " + model_name);
    }
    cols.joint.push_back(it->second);
  }
  return cols;
}

}  // namespace

JointSamples readJointSamples(std::istream& in, const std::string& raw_source,
                              const RobotModel& model, std::size_t max_rows) {
  JointSamples s;
  s.source = shownPath(raw_source);  // a path may be binary
  for (const Joint& j : model.getJoints()) s.joint_names.push_back(j.name);
  TextLineReader reader(in, s.source, kMaxSessionCsvLineBytes);
  std::string line;
  if (!reader.next(line) || isBlankLine(line)) {
    throw std::runtime_error(s.source + ": empty file (expected a header time_s," +
                             listed(s.joint_names, kJointPrefix) + ")");
  }
  const SampleColumns cols = readHeader(reader, line, model, s.joint_names);
  const std::vector<std::string> header = splitCsvCells(line, cols.fields);
  while (reader.next(line)) {
    if (isBlankLine(line)) continue;
    const std::string where = reader.where();
    const std::size_t fields = countCsvFields(line);
    if (fields != cols.fields) {
      throw std::runtime_error(where + std::to_string(fields) + " fields, expected " +
                               std::to_string(cols.fields) + " (as the header, line 1)");
    }
    if (s.numRows() == max_rows) {
      throw std::runtime_error(where + "more than " + std::to_string(max_rows) +
                               " data rows (the limit); split the session into shorter ones");
    }
    const std::vector<std::string> cells = splitCsvCells(line, fields);
    const double t = parseCsvNumber(cells[cols.time], where, kTimeColumn);
    if (t < 0.0) {
      throw std::runtime_error(where + "time_s " + shortestText(t) +
                               " s is negative (time starts at 0 s or later)");
    }
    if (s.numRows() > 0 && !(t > s.time_s.back())) {
      throw std::runtime_error(where + "time_s " + shortestText(t) + " s does not increase (line " +
                               std::to_string(s.line.back()) + ": " +
                               shortestText(s.time_s.back()) + " s)");
    }
    for (std::size_t j = 0; j < cols.joint.size(); ++j) {
      s.q.push_back(parseCsvNumber(cells[cols.joint[j]],
                                   where + "joint " + quoteInput(s.joint_names[j]) + ", ",
                                   header[cols.joint[j]]));
    }
    s.time_s.push_back(t);
    s.line.push_back(reader.lineNumber());
  }
  if (s.numRows() < 2) {
    throw std::runtime_error(s.source + ": " + std::to_string(s.numRows()) +
                             " data row(s): a program needs at least 2 (a start and an end)");
  }
  return s;
}

JointSamples readJointSamples(const std::string& path, const RobotModel& model,
                              std::size_t max_rows) {
  std::ifstream in = openTextInput(path, "a session CSV with time_s and q_<joint> columns");
  return readJointSamples(in, path, model, max_rows);
}

}  // namespace haptictwin
