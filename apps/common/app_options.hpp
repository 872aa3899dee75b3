// Command-line and config-file options shared by the apps (Boost.Program_options): robot model,
// twin parameters and placement, each with its unit in the --help text.
#pragma once

#include <boost/program_options.hpp>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "command_line.hpp"
#include "contact_options.hpp"
#include "haptictwin/io/text_fields.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/twin.hpp"
#include "option_ranges.hpp"

namespace haptictwin::app {

/// po::value(&v) with v's current value as its default, shown in --help in shortest form.
template <class T>
boost::program_options::typed_value<T>* withDefault(T& v) {
  return boost::program_options::value(&v)->default_value(v, shortestText(static_cast<double>(v)));
}

/// withDefault(v), checked at notify against the range of `option` (its name without "--") in
/// option_ranges; a value outside it throws std::invalid_argument naming the option and range.
template <class T>
boost::program_options::typed_value<T>* withRange(T& v, const std::string& option) {
  checkOptionValue(option, static_cast<double>(v));  // the default itself is in range
  return withDefault(v)->notifier(
      [option](const T& x) { checkOptionValue(option, static_cast<double>(x)); });
}

/// Parses "a,b,c" (or space separated) into numbers; throws std::invalid_argument naming the
/// option, the text and the expected count (0: any count).
std::vector<double> parseNumbers(const std::string& option, const std::string& text,
                                 std::size_t expected = 0);

/// The pose of x, y, z (m) and roll, pitch, yaw (rad; fixed-axis x-y-z as URDF).
Eigen::Isometry3d makePose(double x, double y, double z, double roll, double pitch, double yaw);

/// Parses "x,y,z,roll,pitch,yaw" (m, rad; roll-pitch-yaw as URDF) into a pose.
Eigen::Isometry3d parsePose(const std::string& option, const std::string& text);

/// Refuses (std::invalid_argument, without naming the option: setEntry does) a text that is not
/// a pose x,y,z (m),roll,pitch,yaw (rad) of six finite numbers, or whose translation is beyond
/// kMaxPlacementTranslation_m (what a Twin accepts as a placement; an offset that far is as
/// absurd): the one check of every pose option (--X_HR, --X_EF, offsets, start poses) at the parse.
void checkPoseText(const std::string& text);

/// "" when duration_s (s) is a session's duration, else what is wrong ("-3 s: must be > 0 s"):
/// the one check of a scripted session's --duration, at the parse (sessionDurationEntry).
std::string sessionDurationProblem(double duration_s);

/// `path` without a trailing ".csv" (the stem that sidecars and plots are named after).
std::string stemOf(const std::string& path);

/// How messages name a built-in config whose source file is not given.
inline constexpr const char* kBuiltinConfigSource = "<built-in scenario>";

/// The common parse of haptictwin-run, the closed-loop apps and the node (command_line.hpp):
/// --help, --list-models and --config beside `desc`. The command line wins over the --config
/// file, which wins over `builtin_config` (key = value text, may be empty). --help prints
/// `help_header`, the options, the built-in models and `help_footer`; --help and --list-models
/// return false. Otherwise `vm` is stored and notified and true is returned; `origins`
/// (optional) tells where each value came from (layer 0 the command line, 1 --config, 2 the
/// built-in config, named `builtin_source` in messages: its file in the source tree,
/// "apps/panda/panda.ini"). `positional` (optional): the options bare words fill
/// (parseCommandLine). Throws CommandLineError for what the user typed, std::runtime_error for
/// an unreadable --config file.
bool parseAppOptions(
    int argc, const char* const* argv, const boost::program_options::options_description& desc,
    const std::string& config_help, const std::string& help_header, const std::string& help_footer,
    const std::string& builtin_config, boost::program_options::variables_map& vm, std::ostream& out,
    OptionOrigins* origins = nullptr, const std::string& builtin_source = kBuiltinConfigSource,
    const boost::program_options::positional_options_description* positional = nullptr);

struct ModelOptions {
  std::string builtin = kDefaultBuiltinModel;
  std::string urdf, base, tip;
  double scale = 0.0;  // 0: the built-in recommendation, or 1 for a URDF file
  std::string q0;
  bool clamp_initial = false;
};

/// Everything a twin is built from: the model, its parameters, its placement texts (x,y,z (m),
/// roll,pitch,yaw (rad)), the engine with its settings and the contact with the work cell. Its
/// options: twinOptionTable() (the `engine` key sets engine.kind; the Simbody settings have no
/// option: the other stepper allocates per step and is for measurements, tools/solver_sweep;
/// engine.contact is built by makeTwin from `contact`).
struct TwinOptions {
  ModelOptions model;
  TwinParameters params;
  std::string X_HR = "0,0,0,0,0,0", X_EF = "0,0,0,0,0,0";
  EngineOptions engine;
  ContactOptions contact;
};

/// Adds the model options (--model ... --clamp-initial) to `model` and the twin's parameters,
/// placement and engine to `twin`, all from twinOptionTable().
void addTwinOptions(boost::program_options::options_description& model,
                    boost::program_options::options_description& twin, TwinOptions& o);

struct LoadedModel {
  std::shared_ptr<const RobotModel> model;
  Eigen::VectorXd q0;
  OutOfLimits out_of_limits = OutOfLimits::kReject;
};

/// Loads the model the options name and the initial configuration (from --q0, else the
/// built-in home, else the model's default). Throws ModelError / std::invalid_argument.
LoadedModel loadModel(const ModelOptions& o);

/// The URDF text of the model the options name: the built-in model's, or the file's (unscaled,
/// as written). For the views and the ROS 2 robot description. Throws std::runtime_error naming
/// a file that cannot be read.
std::string readModelUrdf(const ModelOptions& o);

/// A twin built from options, with the model it was loaded from (its q0 and out-of-limits rule).
struct BuiltTwin {
  LoadedModel loaded;
  Twin twin;
  /// What the twin touches (its engine's EngineOptions::contact); null: free space.
  std::shared_ptr<const ContactModel> contact;
};

/// The one way the apps build a twin: loads the model, parses q0 and the poses, constructs the
/// twin on the named engine. A control period dt_s (s) beyond the twin's stable time step is
/// refused here, before any step (ParameterError "<dt_what>: time step ...: use --dt ... or
/// less, ..., or raise --I-main ..."; dt_what names where dt came from: "--dt", "--rate", "dt"
/// in a manifest's job, whose report adds the job). The twin's parameters are named as options
/// with `option_prefix` ("--"; "" for a manifest's keys). With a --scene (or --self-collision)
/// the contact model is built first (makeContactModel; a contact option without either is
/// refused, ParameterError naming it). Throws ModelError / ParameterError /
/// std::invalid_argument.
BuiltTwin makeTwin(const TwinOptions& o, double dt_s, const std::string& dt_what,
                   const std::string& option_prefix = "--");

/// Prints the built-in models, one per line.
void printBuiltinModels(std::ostream& out);

}  // namespace haptictwin::app
