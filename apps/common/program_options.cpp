#include "program_options.hpp"

#include "haptictwin/ros2/ros2_names.hpp"
#include "option_tables.hpp"
#include "option_tables_ros2.hpp"

namespace haptictwin::app {

namespace po = boost::program_options;

namespace {

using P = ProgramOptions;

OptionTable<P> makeProgramTable() {
  OptionTable<P> t = {
      pathOrNameEntry<P>("input", HT_MEMBER(P, input),
                         "session CSV to make the program of (also the first bare argument): "
                         "time_s and q_<joint> per joint (a haptictwin-run, node or batch CSV)"),
      numberEntry<P>("tolerance", HT_MEMBER(P, tolerance), "rad or m",
                     "waypoint tolerance: the program's polyline stays this close to every row "
                     "(0 keeps every row)"),
      pathOrNameEntry<P>("joint-limits", HT_MEMBER(P, joint_limits),
                         "ROS joint_limits YAML (max_velocity, max_acceleration per joint; "
                         "lowers the URDF's velocity limits it gives; a higher one is not used)"),
      numberEntry<P>("max-velocity", HT_MEMBER(P, max_velocity), "rad/s or m/s",
                     "velocity limit of the joints that have none in the URDF or the YAML only "
                     "(0: none, such a joint is refused)"),
      numberEntry<P>("velocity-scale", HT_MEMBER(P, velocity_scale), kDimensionless,
                     "fraction of each velocity limit the program may use"),
      numberEntry<P>("acceleration-scale", HT_MEMBER(P, acceleration_scale), kDimensionless,
                     "fraction of each acceleration limit the program may use"),
      numberEntry<P>("start-time", HT_MEMBER(P, start_time_s), "s",
                     "time_from_start of the first point: the controller's time to bring the "
                     "robot from where it is to the program's start"),
      pathOrNameEntry<P>("output", HT_MEMBER(P, output),
                         "output stem: <stem>.csv, .yaml, .goal.yaml, .png, .json (default: the "
                         "input's stem + .program)"),
      boolEntry<P>("plot", HT_MEMBER(P, plot),
                   "draw the joint velocities against their limits as <stem>.png (needs "
                   "gnuplot)"),
      flagEntry<P>("ros2-publish", HT_MEMBER(P, ros2_publish),
                   "publish the retimed program once as trajectory_msgs/JointTrajectory after "
                   "the files are written (reliable; waits for a subscriber and its ack)"),
      textEntry<P>("ros2-topic", HT_MEMBER(P, ros2_topic),
                   "ROS 2 topic of the JointTrajectory (a ROS name, on the wire rt/<name>)",
                   [](const std::string& name) { checkRos2TopicName("the topic", name); }),
      ros2DomainEntry<P>(HT_MEMBER(P, ros2_domain)),
      numberEntry<P>("ros2-match-timeout", HT_MEMBER(P, ros2_match_timeout_s), "s",
                     "how long --ros2-publish waits for a subscriber"),
      numberEntry<P>("ros2-ack-timeout", HT_MEMBER(P, ros2_ack_timeout_s), "s",
                     "how long --ros2-publish waits for the subscribers' acknowledgement"),
  };
  for (OptionEntry<P>& e : t) {
    if (e.key == "output") e.short_name = 'o';
  }
  return t;
}

}  // namespace

const OptionTable<ModelOptions>& programModelTable() {
  static const OptionTable<ModelOptions> table =
      without(modelOptionTable(), {"q0", "clamp-initial"});
  return table;
}

const OptionTable<ProgramOptions>& programOptionTable() {
  static const OptionTable<ProgramOptions> table = makeProgramTable();
  return table;
}

bool parseProgramOptions(int argc, const char* const* argv, ProgramOptions& o, std::ostream& out) {
  po::options_description program("Program");
  addOptions(program, programOptionTable(), o);
  po::options_description model("Robot model (default: the one the session's JSON names)");
  addOptions(model, programModelTable(), o.model);
  po::options_description all;
  all.add(program).add(model);
  po::positional_options_description positional;
  positional.add("input", 1);
  po::variables_map vm;
  if (!parseAppOptions(
          argc, argv, all,
          "INI-style config file with any of the long options below (key = value); "
          "the command line wins",
          "Usage: haptictwin-program SESSION.csv [options]\nMakes the robot program "
          "of a recorded session: waypoints, checked and retimed to the joints' "
          "limits, as CSV, JointTrajectory YAML and a velocity plot (docs/program.md).\n",
          "", "", vm, out, nullptr, kBuiltinConfigSource, &positional)) {
    return false;
  }
  for (const OptionEntry<ModelOptions>& e : programModelTable()) {
    if (vm.count(e.key) && !vm[e.key].defaulted()) o.model_given = true;
  }
  checkOptions([&] {
    const auto given = [&](const char* key) { return vm.count(key) && !vm[key].defaulted(); };
    if (!given("model") && !given("urdf")) {
      for (const char* key : {"scale", "base", "tip"}) {
        if (given(key)) {
          throw std::invalid_argument(std::string("--") + key +
                                      " without --model or --urdf: give --model or --urdf too, "
                                      "or leave them out to use the session's model");
        }
      }
    }
    if (o.input.empty()) {
      throw std::invalid_argument("no session CSV: give it as the first argument or --input");
    }
  });
  return true;
}

std::string programOutputStem(const ProgramOptions& o) {
  return o.output.empty() ? stemOf(o.input) + ".program" : o.output;
}

}  // namespace haptictwin::app
