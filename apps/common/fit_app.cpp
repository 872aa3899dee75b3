#include "fit_app.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <iomanip>
#include <limits>
#include <sstream>
#include <tuple>

#include "fit_options.hpp"
#include "haptictwin/fit/fit_plot.hpp"
#include "haptictwin/fit/placement_search.hpp"
#include "haptictwin/fit/workspace_fit.hpp"
#include "haptictwin/io/json.hpp"
#include "haptictwin/io/number_text.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/program/joint_samples.hpp"
#include "haptictwin/sim/rotation_math.hpp"
#include "haptictwin/util/sha256.hpp"
#include "session_model.hpp"
#include "stem_outputs.hpp"

namespace haptictwin::app {
namespace {

constexpr const char* kTool = "haptictwin-fit";
// Slices shown in the report of where the workspace fails, and the fewest samples a slice needs
// to be shown (fewer say nothing about the slice).
constexpr std::size_t kWorstSlicesShown = 5;
constexpr std::size_t kMinSliceSamples = 10;
// The search's samples are drawn from --seed mixed with this, apart from the workspace's.
constexpr std::uint64_t kSearchSeedMix = 0x9e3779b97f4a7c15ull;

std::string percent(double fraction) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << 100.0 * fraction << " %";
  return s.str();
}

// x,y,z,roll,pitch,yaw of X (m, rad; Rz(yaw) Ry(pitch) Rx(roll), as --X_HR is parsed).
std::string poseText(const Eigen::Isometry3d& X) {
  const Eigen::Vector3d rpy = calcRollPitchYaw(X.linear());
  const Eigen::Vector3d& p = X.translation();
  // Rounded to a micrometre and a microradian: a ready-to-use value, not a record.
  const auto r = [](double v) { return shortestText(std::round(v * 1e6) / 1e6 + 0.0); };
  std::ostringstream s;
  s << r(p.x()) << "," << r(p.y()) << "," << r(p.z()) << "," << r(rpy.x()) << "," << r(rpy.y())
    << "," << r(rpy.z());
  return s.str();
}

// The CSV of checked configurations: one row each (docs/fit.md, "Outputs").
void writeSamplesCsv(std::ostream& s, const RobotModel& pr, const RobotModel& hr,
                     const FitResult& r, const JointSamples* session) {
  s << std::setprecision(17);
  s << (session ? "time_s,line," : "sample,");
  for (const Joint& j : pr.getJoints()) s << "q_" << j.name << ",";
  s << "p_RE_x,p_RE_y,p_RE_z,p_HF_x,p_HF_y,p_HF_z,reach,";
  for (const Joint& j : hr.getJoints()) s << "q_HR_" << j.name << ",";
  s << "residual_m,residual_rad,joint_margin,limiting_joint,condition_number\n";
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    const FitSample& f = r.samples[k];
    if (session) {
      s << session->time_s[k] << "," << session->line[k] << ",";
    } else {
      s << k << ",";
    }
    for (Eigen::Index i = 0; i < f.q_PR.size(); ++i) s << f.q_PR(i) << ",";
    const Eigen::Vector3d& p = f.X_RE.translation();
    const Eigen::Vector3d& h = f.X_HF.translation();
    s << p.x() << "," << p.y() << "," << p.z() << "," << h.x() << "," << h.y() << "," << h.z()
      << "," << toString(f.ik.reach) << ",";
    for (int i = 0; i < hr.getNumJoints(); ++i) {
      if (f.ik.q.size()) s << f.ik.q(i);
      s << ",";
    }
    if (f.ik.q.size()) {
      s << f.ik.residual_m << "," << f.ik.residual_rad << "," << f.ik.joint_margin << ","
        << (f.ik.limiting_joint >= 0 ? hr.getJoint(f.ik.limiting_joint).name : "") << ","
        << f.ik.condition_number;
    } else {
      s << ",,,,";
    }
    s << "\n";
  }
}

Json countsJson(const FitResult& r) {
  Json j;
  for (Reach reach :
       {Reach::kReachable, Reach::kNearSingular, Reach::kJointLimits, Reach::kOutOfReach}) {
    j[toString(reach)] = r.count[static_cast<int>(reach)];
  }
  return j;
}

void printCounts(std::ostream& out, const FitResult& r, const IkSettings& ik) {
  out << r.count[static_cast<int>(Reach::kNearSingular)] << " near a singularity (condition > "
      << shortestText(ik.max_condition_number) << "), "
      << r.count[static_cast<int>(Reach::kJointLimits)] << " beyond a joint limit (margin "
      << shortestText(ik.joint_margin) << "), " << r.count[static_cast<int>(Reach::kOutOfReach)]
      << " out of reach";
}

// Along a session: the first row lost, the haptic robot's smallest joint margin and largest
// condition number over the reachable rows.
struct SessionStats {
  std::size_t first_lost = std::numeric_limits<std::size_t>::max();
  std::size_t margin_row = 0, condition_row = 0, step_row = 0;
  double margin = std::numeric_limits<double>::infinity(), condition = 0.0;
  int margin_joint = -1;
  // The largest change of one haptic robot joint between two reachable rows (rad or m): a jump
  // is the IK changing branch (elbow, wrist), which the robot could not follow in one row.
  double step = 0.0;
  int step_joint = -1;
};

SessionStats sessionStats(const FitResult& r) {
  SessionStats s;
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    const IkSolution& ik = r.samples[k].ik;
    if (ik.reach != Reach::kReachable) {
      s.first_lost = std::min(s.first_lost, k);
      continue;
    }
    if (ik.joint_margin < s.margin) {
      s.margin = ik.joint_margin;
      s.margin_joint = ik.limiting_joint;
      s.margin_row = k;
    }
    if (ik.condition_number > s.condition) {
      s.condition = ik.condition_number;
      s.condition_row = k;
    }
    const IkSolution& before = r.samples[k > 0 ? k - 1 : 0].ik;
    if (k > 0 && before.reach == Reach::kReachable) {
      for (Eigen::Index i = 0; i < ik.q.size(); ++i) {
        const double d = std::abs(ik.q(i) - before.q(i));
        if (d > s.step) {
          s.step = d;
          s.step_joint = static_cast<int>(i);
          s.step_row = k;
        }
      }
    }
  }
  return s;
}

SearchBounds searchBounds(const FitOptions& o, const HapticRobotIk& ik, double model_scale) {
  SearchBounds b;
  const double reach = ik.getReach_m();
  const auto range = [](const std::string& option, const std::string& text, double lo, double hi,
                        double out[2]) {
    const std::pair<double, double> r =
        text.empty() ? std::make_pair(lo, hi) : parseRangeText(option, text);
    out[0] = r.first;
    out[1] = r.second;
  };
  range("--search-x", o.search_x, -0.5 * reach, 0.5 * reach, b.x_m);
  range("--search-y", o.search_y, -0.5 * reach, 0.5 * reach, b.y_m);
  range("--search-z", o.search_z, -0.25 * reach, 0.25 * reach, b.z_m);
  range("--search-yaw", o.search_yaw, -M_PI, M_PI, b.yaw_rad);
  b.scales = o.search_scales.empty() ? std::vector<double>{model_scale}
                                     : parseNumbers("--search-scales", o.search_scales, 0);
  b.resolution_m = o.search_resolution_m;
  b.resolution_rad = o.search_resolution_rad;
  return b;
}

}  // namespace

int runFitApp(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  FitOptions o;
  if (!parseFitOptions(argc, argv, o, out)) return 0;

  // The PR's model: the options given, else the session's JSON's, else the default model.
  ModelOptions model_options = o.twin.model;
  std::string model_origin =
      o.model_given ? (model_options.urdf.empty() ? "--model" : "--urdf") : "the default --model";
  if (!o.model_given && !o.session.empty()) {
    const SessionModel chosen = modelFromSessionJson(o.session);
    model_options = chosen.options;
    model_origin = chosen.origin;
  }
  // The placement: the options given, else the one the session's sidecar recorded.
  std::string X_HR = o.twin.X_HR, X_EF = o.twin.X_EF, placement_origin = "--X_HR, --X_EF";
  std::string recorded_note;
  if (!o.session.empty()) {
    const SessionPlacement recorded = placementFromSessionJson(o.session);
    for (const auto& [given, text, value, option] :
         {std::make_tuple(o.X_HR_given, &X_HR, recorded.X_HR, "X_HR"),
          std::make_tuple(o.X_EF_given, &X_EF, recorded.X_EF, "X_EF")}) {
      if (value.empty()) continue;
      try {
        checkPoseText(value);
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(recorded.origin + ": parameters." + option + " " +
                                 quoteInput(value) + ": " + e.what());
      }
      if (!given) {
        *text = value;
        placement_origin = "the session's " + recorded.origin;
      } else if (value != *text) {
        recorded_note += std::string("  note: the session was recorded at --") + option + " " +
                         value + " (" + recorded.origin + "); checked at the given " + *text + "\n";
      }
    }
  }

  // Every input is loaded and checked before any output or directory is touched.
  const LoadedModel loaded = loadModel(model_options);
  const RobotModel& pr = *loaded.model;
  FitPlacement placement;
  placement.X_HR = parsePose("--X_HR", X_HR);
  placement.X_EF = parsePose("--X_EF", X_EF);
  const auto hr = std::make_shared<const RobotModel>(loadHapticRobotOption(o.haptic_robot));
  const HapticRobotIk ik(hr, o.ik);
  const IkWorkers workers(ik, o.threads);
  const Eigen::VectorXd q_HR_home = hapticRobotHome(o.haptic_robot, *hr);
  JointSamples rows;
  if (!o.session.empty()) rows = readJointSamples(o.session, pr, kMaxFitSamples);
  const SearchBounds bounds = o.search ? searchBounds(o, ik, pr.getScale()) : SearchBounds{};

  std::vector<OutputFile> files;
  if (o.samples > 0) files.push_back({"csv", o.output + ".csv", ""});
  if (!o.session.empty()) files.push_back({"session_csv", o.output + ".session.csv", ""});
  if (o.plot) files.push_back({"png", o.output + ".png", ""});
  const std::string sidecar_path = o.output + ".json";
  InputIndex inputs;
  if (!o.session.empty()) {
    inputs.add(o.session, "session CSV", "--session");
    inputs.add(sessionJsonPath(o.session), "session's JSON", "--session");
  }
  if (!model_options.urdf.empty()) inputs.add(model_options.urdf, "URDF", model_origin);
  if (!isBuiltinModel(o.haptic_robot.model)) {
    inputs.add(o.haptic_robot.model, "haptic robot's URDF", "--haptic-robot");
  }
  checkStemOutputs(files, sidecar_path, inputs, err, kTool);

  out << "programmed " << pr.getRobotName() << " (" << pr.getSource() << "), " << pr.getBaseLink()
      << " -> " << pr.getTipLink() << ", scale " << shortestText(pr.getScale()) << ", from "
      << model_origin << "\n";
  out << "haptic     " << hr->getRobotName() << " (" << hr->getSource() << "), "
      << hr->getBaseLink() << " -> " << hr->getTipLink() << ", reach at most "
      << std::setprecision(4) << ik.getReach_m() << " m\n";
  out << "placement  --X_HR " << X_HR << " --X_EF " << X_EF << " (from " << placement_origin
      << ")\n"
      << recorded_note;

  Json report;
  report["tool"] = kTool;
  report["programmed_robot"] = {{"source", pr.getSource()},
                                {"base_link", pr.getBaseLink()},
                                {"tip_link", pr.getTipLink()},
                                {"scale", pr.getScale()},
                                {"from", model_origin}};
  report["haptic_robot"] = {{"source", hr->getSource()},
                            {"base_link", hr->getBaseLink()},
                            {"flange_link", hr->getTipLink()},
                            {"reach_m", ik.getReach_m()}};
  report["X_HR"] = X_HR;
  report["X_EF"] = X_EF;
  report["placement_from"] = placement_origin;
  report["ik"] = {{"tolerance_m", o.ik.tolerance_m},
                  {"tolerance_rad", o.ik.tolerance_rad},
                  {"joint_margin", o.ik.joint_margin},
                  {"max_condition_number", o.ik.max_condition_number},
                  {"starts", o.ik.starts},
                  {"max_iterations", o.ik.max_iterations}};
  bool fits = true;

  // The sampled workspace, drawn once in the unit cube: the check here and each search
  // candidate's confirmation map the same samples onto the PR at their scale.
  const std::vector<Eigen::VectorXd> workspace_unit =
      sampleUnitCube(pr.getNumJoints(), o.samples, o.seed);
  const auto configurationsOf = [&](const RobotModel& model) {
    std::vector<Eigen::VectorXd> q;
    q.reserve(workspace_unit.size());
    for (const Eigen::VectorXd& u : workspace_unit) q.push_back(unitToConfiguration(model, u));
    return q;
  };
  FitResult workspace;
  if (o.samples > 0) {
    const std::vector<Eigen::VectorXd> q = configurationsOf(pr);
    workspace = checkFit(pr, workers, placement, q, q_HR_home, FitSeeding::kHome);
    const bool ok = workspace.coverage() >= o.target_coverage;
    fits = fits && ok;
    out << "workspace  " << percent(workspace.coverage()) << " of " << o.samples
        << " sampled configurations reachable (target " << percent(o.target_coverage) << "); ";
    printCounts(out, workspace, o.ik);
    out << "\n";
    std::vector<JointRegion> slices = coverageByJointRange(pr, workspace, static_cast<int>(o.bins));
    Json regions = Json::array();
    for (const JointRegion& g : slices) {
      regions.push_back({{"joint", pr.getJoint(g.joint).name},
                         {"lower", g.lower},
                         {"upper", g.upper},
                         {"samples", g.samples},
                         {"reachable", g.reachable}});
    }
    slices.erase(std::remove_if(slices.begin(), slices.end(),
                                [&](const JointRegion& g) {
                                  return g.samples < kMinSliceSamples ||
                                         g.coverage() >= workspace.coverage();
                                }),
                 slices.end());
    std::stable_sort(slices.begin(), slices.end(), [](const JointRegion& a, const JointRegion& b) {
      return a.coverage() < b.coverage();
    });
    if (workspace.reachable() < workspace.samples.size() && !slices.empty()) {
      out << "where it fails (the PR's joint ranges of least coverage)\n";
      for (std::size_t k = 0; k < std::min(kWorstSlicesShown, slices.size()); ++k) {
        const JointRegion& g = slices[k];
        const Joint& j = pr.getJoint(g.joint);
        out << "  " << std::left << std::setw(20) << j.name << std::right << " in ["
            << std::setprecision(4) << g.lower << ", " << g.upper << "] " << positionUnit(j.type)
            << ": " << percent(g.coverage()) << " of " << g.samples << "\n";
      }
    }
    report["workspace"] = {{"samples", o.samples},
                           {"seed", o.seed},
                           {"coverage", workspace.coverage()},
                           {"target_coverage", o.target_coverage},
                           {"fits", ok},
                           {"counts", countsJson(workspace)},
                           {"regions", regions}};
  }

  // The recorded session, row by row, each IK started from the previous row's solution.
  FitResult session;
  if (!o.session.empty()) {
    std::vector<Eigen::VectorXd> q;
    for (std::size_t k = 0; k < rows.numRows(); ++k) {
      Eigen::VectorXd row(pr.getNumJoints());
      for (int i = 0; i < pr.getNumJoints(); ++i) row(i) = rows.at(k, static_cast<std::size_t>(i));
      q.push_back(row);
    }
    session = checkFit(pr, ik, placement, q, q_HR_home, FitSeeding::kContinuous);
    const SessionStats st = sessionStats(session);
    const bool ok = session.reachable() == session.samples.size();
    fits = fits && ok;
    out << "session    " << shownPath(o.session) << ": " << percent(session.coverage()) << " of "
        << rows.numRows() << " rows reachable; ";
    printCounts(out, session, o.ik);
    out << "\n";
    Json js = {{"file", o.session},
               {"sha256", sha256HexOfFile(o.session)},
               {"rows", rows.numRows()},
               {"coverage", session.coverage()},
               {"fits", ok},
               {"counts", countsJson(session)}};
    if (!ok) {
      const std::size_t k = st.first_lost;
      out << "  first lost at " << shortestText(rows.time_s[k]) << " s (" << shownPath(o.session)
          << ":" << rows.line[k] << "): " << toString(session.samples[k].ik.reach) << "\n";
      js["first_lost"] = {{"time_s", rows.time_s[k]},
                          {"line", rows.line[k]},
                          {"reach", toString(session.samples[k].ik.reach)}};
    }
    if (st.margin_joint >= 0) {
      out << "  the haptic robot's smallest joint margin " << std::setprecision(4) << st.margin
          << " " << positionUnit(hr->getJoint(st.margin_joint).type) << " ("
          << hr->getJoint(st.margin_joint).name << " at "
          << shortestText(rows.time_s[st.margin_row]) << " s), largest condition number "
          << st.condition << " (at " << shortestText(rows.time_s[st.condition_row]) << " s)\n";
      js["smallest_joint_margin"] = {{"value", st.margin},
                                     {"joint", hr->getJoint(st.margin_joint).name},
                                     {"time_s", rows.time_s[st.margin_row]}};
      js["largest_condition_number"] = {{"value", st.condition},
                                        {"time_s", rows.time_s[st.condition_row]}};
    }
    if (st.step_joint >= 0) {
      const Joint& j = hr->getJoint(st.step_joint);
      out << "  the haptic robot's largest joint step between rows " << std::setprecision(4)
          << st.step << " " << positionUnit(j.type) << " (" << j.name << " at "
          << shortestText(rows.time_s[st.step_row]) << " s, " << shownPath(o.session) << ":"
          << rows.line[st.step_row] << ")\n";
      js["largest_joint_step"] = {{"value", st.step},
                                  {"joint", j.name},
                                  {"time_s", rows.time_s[st.step_row]},
                                  {"line", rows.line[st.step_row]}};
    }
    report["session"] = js;
  }

  // Where to put it: per scale, the best X_HR found on the search's samples, then confirmed on
  // all samples at the pose as printed (what a rerun with it gives).
  if (o.search) {
    // Samples of their own (another seed), so that the confirmation on all samples is a check.
    const std::vector<Eigen::VectorXd> u =
        sampleUnitCube(pr.getNumJoints(), o.search_samples, o.seed ^ kSearchSeedMix);
    const ModelAtScale at = [&](double scale) {
      ModelOptions m = model_options;
      m.scale = scale;
      return loadModel(m).model;
    };
    const std::vector<PlacementCandidate> found =
        searchPlacement(at, workers, placement.X_HR, placement.X_EF, u, q_HR_home, bounds);
    out << "search     x [" << bounds.x_m[0] << ", " << bounds.x_m[1] << "] m, y [" << bounds.y_m[0]
        << ", " << bounds.y_m[1] << "] m, z [" << bounds.z_m[0] << ", " << bounds.z_m[1]
        << "] m, yaw [" << bounds.yaw_rad[0] << ", " << bounds.yaw_rad[1] << "] rad, on "
        << o.search_samples << " samples of their own"
        << (o.samples > 0 ? ", each best confirmed on all " + std::to_string(o.samples) : "")
        << "\n";
    Json candidates = Json::array();
    const PlacementCandidate* pick = nullptr;
    double pick_coverage = 0.0;
    for (const PlacementCandidate& c : found) {
      const std::string X_HR_text = poseText(c.X_HR);
      double confirmed = c.coverage;  // without workspace samples, the search's own
      if (o.samples > 0) {
        FitPlacement p = placement;
        p.X_HR = parsePose("--X_HR", X_HR_text);
        const std::shared_ptr<const RobotModel> scaled = at(c.scale);
        confirmed =
            checkFit(*scaled, workers, p, configurationsOf(*scaled), q_HR_home, FitSeeding::kHome)
                .coverage();
      }
      out << "  --scale " << shortestText(c.scale) << " --X_HR " << X_HR_text << "  "
          << percent(c.coverage) << " of the search's samples";
      if (o.samples > 0) out << ", " << percent(confirmed) << " of all";
      out << " (" << c.evaluations << " placements tried)";
      // A best on the edge of the bounds may be better beyond it.
      std::string edges;
      const std::pair<const char*, std::pair<double, const double*>> coords[] = {
          {"--search-x", {c.placement.x, bounds.x_m}},
          {"--search-y", {c.placement.y, bounds.y_m}},
          {"--search-z", {c.placement.z, bounds.z_m}}};
      for (const auto& [option, v] : coords) {
        if (v.second[0] < v.second[1] && (v.first == v.second[0] || v.first == v.second[1])) {
          edges += std::string(edges.empty() ? "" : ", ") + option;
        }
      }
      if (!edges.empty()) out << ", on the edge of " << edges << ": a wider range may do better";
      out << "\n";
      candidates.push_back({{"scale", c.scale},
                            {"X_HR", X_HR_text},
                            {"coverage_search_samples", c.coverage},
                            {"coverage", confirmed},
                            {"evaluations", c.evaluations}});
      // The largest scale whose confirmed coverage reaches the target; else the best coverage.
      const bool meets = confirmed >= o.target_coverage;
      const bool pick_meets = pick && pick_coverage >= o.target_coverage;
      if (!pick || (meets && (!pick_meets || c.scale > pick->scale)) ||
          (!meets && !pick_meets && confirmed > pick_coverage)) {
        pick = &c;
        pick_coverage = confirmed;
      }
    }
    Json js = {{"x_m", {bounds.x_m[0], bounds.x_m[1]}},
               {"y_m", {bounds.y_m[0], bounds.y_m[1]}},
               {"z_m", {bounds.z_m[0], bounds.z_m[1]}},
               {"yaw_rad", {bounds.yaw_rad[0], bounds.yaw_rad[1]}},
               {"samples", o.search_samples},
               {"candidates", candidates}};
    if (pick) {
      const bool meets = pick_coverage >= o.target_coverage;
      out << "recommended --scale " << shortestText(pick->scale) << " --X_HR "
          << poseText(pick->X_HR) << " (" << percent(pick_coverage)
          << (o.samples > 0 ? " of all samples" : " of the search's samples")
          << (meets ? ", at or above the target)" : ": below the target, the best found)") << "\n";
      js["recommended"] = {{"scale", pick->scale},
                           {"X_HR", poseText(pick->X_HR)},
                           {"coverage", pick_coverage},
                           {"meets_target", meets}};
    }
    report["search"] = js;
  }

  // The outputs, the sidecar last.
  const FitResult& drawn = o.samples > 0 ? workspace : session;
  for (OutputFile& f : files) {
    if (f.role == "csv") {
      f.bytes = toText([&](std::ostream& s) { writeSamplesCsv(s, pr, *hr, workspace, nullptr); });
    }
    if (f.role == "session_csv") {
      f.bytes = toText([&](std::ostream& s) { writeSamplesCsv(s, pr, *hr, session, &rows); });
    }
  }
  if (o.plot) {
    std::string png, why;
    if (plotFitPositions(
            drawn, pr.getRobotName() + " on " + hr->getRobotName() + " at X_HR " + o.twin.X_HR,
            &png, &why)) {
      for (OutputFile& f : files) {
        if (f.role == "png") f.bytes = png;
      }
    } else {
      err << kTool << ": warning: no plot: " << why << "\n";
      files.erase(std::remove_if(files.begin(), files.end(),
                                 [](const OutputFile& f) { return f.role == "png"; }),
                  files.end());
    }
  }
  report["fits"] = fits;
  Json outputs = Json::object();
  for (const OutputFile& f : files) outputs[f.role] = f.path;
  report["outputs"] = outputs;
  publishStemOutputs(files, sidecar_path, toText([&](std::ostream& s) { writeJson(s, report); }));

  out << "verdict    " << (fits ? "FITS" : "DOES NOT FIT");
  if (o.search) out << " at the given --X_HR and scale";
  if (!fits && o.samples > 0 && workspace.coverage() < o.target_coverage) {
    out << ": the workspace's coverage " << percent(workspace.coverage()) << " is below "
        << percent(o.target_coverage);
    if (!o.search) out << " (--search finds a placement and scale)";
  } else if (!fits) {
    out << ": the session leaves the haptic robot's reach";
  }
  out << "\nwrote      ";
  for (const OutputFile& f : files) out << f.path << ", ";
  out << sidecar_path << "\n";
  return fits ? 0 : kFitDoesNotFit;
}

}  // namespace haptictwin::app
