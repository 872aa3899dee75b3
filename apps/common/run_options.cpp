#include "run_options.hpp"

#include "haptictwin/io/timed_csv.hpp"
#include "haptictwin/util/step_count.hpp"
#include "option_tables_session.hpp"

namespace haptictwin::app {

namespace po = boost::program_options;

namespace {

using R = RunOptions;

OptionTable<R> makeRunSessionTable() {
  OptionTable<R> t = {
      sessionDurationEntry<R>(HT_MEMBER(R, duration_s), "simulated duration (> 0)"),
      dtEntry<R>(HT_MEMBER(R, dt_s)),
      enumEntry<R>("profile", HT_MEMBER(R, profile),
                   "scripted operator wrench: tour (sinusoids), push (--push), zero; tour and push "
                   "fade in over 0.5 s and end at --release",
                   {toString(WrenchProfileKind::kTour), toString(WrenchProfileKind::kPush),
                    toString(WrenchProfileKind::kZero)}),
      numberEntry<R>("force-amplitude", HT_MEMBER(R, force_amplitude_N), "N",
                     "tour: amplitude of each force component"),
      numberEntry<R>("moment-amplitude", HT_MEMBER(R, moment_amplitude_Nm), "N m",
                     "tour: amplitude of each moment component"),
      textEntry<R>("push", HT_MEMBER(R, push),
                   "push: wrench at F in H, fx,fy,fz (N),mx,my,mz (N m), faded in over 0.5 s, "
                   "held until --release"),
      pathOrNameEntry<R>("output", HT_MEMBER(R, output),
                         "trajectory CSV to write (docs/csv-schema.md)"),
      pathOrNameEntry<R>("summary", HT_MEMBER(R, summary),
                         "JSON summary to write (default: the output path with .json)"),
      countEntry<R, unsigned>("record-every", HT_MEMBER(R, record_every), kDimensionless,
                              "record every N-th step (1: all)", 1, kMaxSteps),
      pathOrNameEntry<R>("wrench-log", HT_MEMBER(R, wrench_log),
                         "also write the wrench applied in each step as a wrench log (time_s and "
                         "f_F_H/m_F_H), which haptictwin-batch replays bit-exactly"),
      boolEntry<R>("plot", HT_MEMBER(R, plot),
                   "draw the joint trajectories with their limits as <output>.png (needs "
                   "gnuplot)"),
      releaseEntry<R>(HT_MEMBER(R, release), "time at which the operator lets go"),
  };
  for (OptionEntry<R>& e : t) {
    if (e.key == "output") e.short_name = 'o';
  }
  return t;
}

}  // namespace

const OptionTable<RunOptions>& runSessionTable() {
  static const OptionTable<RunOptions> table = makeRunSessionTable();
  return table;
}

po::options_description describeRun(RunOptions& r) {
  po::options_description session("Session");
  addOptions(session, runSessionTable(), r);
  po::options_description model("Robot model");
  po::options_description twin_opts("Twin parameters and placement");
  addTwinOptions(model, twin_opts, r.twin);
  po::options_description views("Views (docs/visual.md)");
  addViewOptions(views, r.view);
  po::options_description all;
  all.add(session).add(model).add(twin_opts).add(views);
  return all;
}

ScriptedWrench makeScript(const RunOptions& r) {
  ScriptedWrench script;
  try {
    script.kind = parseWrenchProfileKind(r.profile);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--profile: ") + e.what());
  }
  script.force_amplitude_N = r.force_amplitude_N;
  script.moment_amplitude_Nm = r.moment_amplitude_Nm;
  const std::vector<double> push = parseNumbers("push", r.push, 6);
  for (const double v : push) checkOptionValue("push", v);
  script.push = Eigen::Map<const Vector6d>(push.data());
  script.release_time_s = r.release.resolve(r.duration_s);
  return script;
}

std::size_t countRunSteps(const RunOptions& r) {
  checkControlPeriod(r.dt_s, r.twin.params.max_dt_s, "--dt");
  const std::size_t steps = countSteps(r.duration_s, r.dt_s, "--duration");
  if (!r.wrench_log.empty() && steps > kMaxTimedCsvRows) {
    // One bound: a wrench log is written only if haptictwin-batch can replay it.
    throw std::invalid_argument(
        "--wrench-log: --duration " + shortestText(r.duration_s) + " s at --dt " +
        shortestText(r.dt_s) + " s is " + std::to_string(steps) + " rows, more than the " +
        std::to_string(kMaxTimedCsvRows) +
        " data rows a wrench log may have (kMaxTimedCsvRows, what haptictwin-batch reads): "
        "shorten --duration or record the session in parts");
  }
  return steps;
}

}  // namespace haptictwin::app
