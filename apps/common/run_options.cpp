#include "run_options.hpp"

#include "haptictwin/util/step_count.hpp"

namespace haptictwin::app {

namespace po = boost::program_options;

po::options_description describeRun(RunOptions& r) {
  static const OptionTable<RunOptions> release_table = {releaseEntry<RunOptions>(
      HT_MEMBER(RunOptions, release), "time at which the operator lets go")};

  po::options_description session("Session");
  session.add_options()("duration", withDefault(r.duration_s), "simulated duration (s)")(
      "dt", withDefault(r.dt_s), "control period, one twin step (s)")(
      "profile", po::value(&r.profile)->default_value(r.profile),
      "scripted operator wrench: tour (sinusoids), push (constant --push), zero")(
      "force-amplitude", withRange(r.force_amplitude_N, "force-amplitude"),
      "tour: amplitude of each force component (N)")(
      "moment-amplitude", withRange(r.moment_amplitude_Nm, "moment-amplitude"),
      "tour: amplitude of each moment component (N m)")(
      "push", po::value(&r.push)->default_value(r.push),
      "push: constant wrench at F in H, fx,fy,fz (N),mx,my,mz (N m)")(
      "output,o", po::value(&r.output)->default_value(r.output),
      "trajectory CSV to write (docs/csv-schema.md)")(
      "summary", po::value(&r.summary),
      "JSON summary to write (default: the output path with .json)")(
      "record-every", countOption(r.record_every, "record-every", 1, kMaxSteps),
      "record every N-th step (1: all)")(
      "wrench-log", po::value(&r.wrench_log),
      "also write the wrench applied in each step as a wrench log (time_s and f_F_H/m_F_H), "
      "which haptictwin-batch replays bit-exactly")(
      "plot", po::value(&r.plot)->default_value(r.plot),
      "draw the joint trajectories with their limits as <output>.png (needs gnuplot)");
  addOptions(session, release_table, r);
  po::options_description model("Robot model");
  po::options_description twin_opts("Twin parameters and placement");
  addTwinOptions(model, twin_opts, r.twin);
  po::options_description views("Views (docs/visual.md)");
  addViewOptions(views, r.view);
  po::options_description all;
  all.add(session).add(model).add(twin_opts).add(views);
  return all;
}

}  // namespace haptictwin::app
