#include "app_options.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "haptictwin/errors.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/io/text_lines.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "option_tables.hpp"

namespace po = boost::program_options;

namespace haptictwin::app {

std::vector<double> parseNumbers(const std::string& option, const std::string& text,
                                 std::size_t expected) {
  // An empty `option`: the caller names it (setJobOption's "<where>: key = value: ").
  const std::string prefix = option.empty() ? "" : "--" + option + ": ";
  std::vector<double> out;
  for (const std::string& token : splitList(text)) {
    double v = 0.0;
    if (!readFiniteNumber(token, v)) {
      throw std::invalid_argument(prefix + quoteInput(token) +
                                  (token == text ? "" : " in " + quoteInput(text)) +
                                  " is not a finite number");
    }
    out.push_back(v);
  }
  if (expected != 0 && out.size() != expected) {
    throw std::invalid_argument(prefix + "expected " + std::to_string(expected) + " numbers, got " +
                                std::to_string(out.size()) + " in " + quoteInput(text));
  }
  return out;
}

Eigen::Isometry3d makePose(double x, double y, double z, double roll, double pitch, double yaw) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() << x, y, z;
  X.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return X;
}

Eigen::Isometry3d parsePose(const std::string& option, const std::string& text) {
  const std::vector<double> v = parseNumbers(option, text, 6);
  return makePose(v[0], v[1], v[2], v[3], v[4], v[5]);
}

void checkPoseText(const std::string& text) {
  const std::vector<double> v = parseNumbers("", text, 6);
  const double distance_m = Eigen::Vector3d(v[0], v[1], v[2]).stableNorm();
  if (distance_m > kMaxPlacementTranslation_m) {
    throw std::invalid_argument("x, y, z is " + shortestText(distance_m) +
                                " m from the origin, beyond " +
                                shortestText(kMaxPlacementTranslation_m) + " m");
  }
}

std::string sessionDurationProblem(double duration_s) {
  return duration_s > 0.0 ? "" : shortestText(duration_s) + " s: must be > 0 s";
}

std::string stemOf(const std::string& path) {
  return path.size() > 4 && path.substr(path.size() - 4) == ".csv" ? path.substr(0, path.size() - 4)
                                                                   : path;
}

bool parseAppOptions(int argc, const char* const* argv, const po::options_description& desc,
                     const std::string& config_help, const std::string& help_header,
                     const std::string& help_footer, const std::string& builtin_config,
                     po::variables_map& vm, std::ostream& out, OptionOrigins* origins,
                     const std::string& builtin_source,
                     const po::positional_options_description* positional) {
  po::options_description general("General");
  general.add_options()("help,h", "print this help")("list-models", "list the built-in models")(
      "config", po::value<std::string>(), config_help.c_str());
  po::options_description all;
  all.add(general).add(desc);
  OptionOrigins own;
  OptionOrigins& from = origins ? *origins : own;
  // The first layer stored wins: command line, then --config, then the built-in config.
  parseCommandLine(argc, argv, all, vm, from, positional);
  if (vm.count("help")) {
    out << help_header << "\n" << all << "\nBuilt-in models:\n";
    printBuiltinModels(out);
    out << help_footer;
    return false;
  }
  if (vm.count("list-models")) {
    printBuiltinModels(out);
    return false;
  }
  if (vm.count("config")) storeConfigFile(vm["config"].as<std::string>(), 1, desc, vm, from);
  if (!builtin_config.empty()) {
    std::istringstream defaults(builtin_config);
    storeConfig(defaults, builtin_source, 2, desc, vm, from);
  }
  notifyOptions(all, vm, from);
  return true;
}

void addTwinOptions(po::options_description& model, po::options_description& twin, TwinOptions& o) {
  const OptionTable<TwinOptions>& all = twinOptionTable();
  for (const OptionEntry<TwinOptions>& e : all) {
    const bool of_model = findEntry(modelOptionTable(), e.key) != nullptr;
    addEntry(of_model ? model : twin, e, o);
  }
}

LoadedModel loadModel(const ModelOptions& o) {
  LoadedModel out;
  if (!o.urdf.empty()) {
    out.model = std::make_shared<const RobotModel>(
        loadRobotModel(o.urdf, {o.base, o.tip, o.scale > 0.0 ? o.scale : 1.0}));
    out.q0 = out.model->getDefaultConfiguration();
  } else {
    const BuiltinModel b = getBuiltinModel(o.builtin);
    ChainSpec chain = b.chain;
    if (!o.base.empty()) chain.base_link = o.base;
    if (!o.tip.empty()) chain.tip_link = o.tip;
    if (o.scale > 0.0) chain.scale = o.scale;
    out.model = std::make_shared<const RobotModel>(
        loadRobotModelFromString(b.urdf, kBuiltinSource + b.name, chain));
    out.q0 = (o.base.empty() && o.tip.empty()) ? getHomeConfiguration(b, *out.model)
                                               : out.model->getDefaultConfiguration();
  }
  if (!o.q0.empty()) {
    const std::vector<double> v =
        parseNumbers("q0", o.q0, static_cast<std::size_t>(out.model->getNumJoints()));
    out.q0 = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  }
  out.out_of_limits = o.clamp_initial ? OutOfLimits::kClamp : OutOfLimits::kReject;
  return out;
}

std::string readModelUrdf(const ModelOptions& o) {
  if (o.urdf.empty()) return getBuiltinModel(o.builtin).urdf;
  std::ifstream in(o.urdf, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  if (!in) throw std::runtime_error(o.urdf + ": cannot read the URDF file");
  return s.str();
}

namespace {

// What an app user types instead of a q0 outside the limits: the option names of
// modelOptionTable() on the command line, its keys in a --config file or a manifest.
std::string outOfLimitsFix() {
  const ParameterNamer option = optionNamer(modelOptionTable());
  const std::string clamp = option("clamp_initial");
  return "give a " + option("q0") + " inside the limits, or add " + clamp +
         " to start on the nearest limit (in a --config file or a manifest: " + clamp.substr(2) +
         " = true)";
}

}  // namespace

BuiltTwin makeTwin(const TwinOptions& o, double dt_s, const std::string& dt_what,
                   const std::string& option_prefix) {
  o.params.validate(optionNamer(twinParameterTable()));  // errors name the options
  checkContactOptions(o.contact, option_prefix);         // before any file is read
  LoadedModel loaded = loadModel(o.model);
  TwinPlacement placement;
  placement.X_HR = parsePose("X_HR", o.X_HR);
  placement.X_EF = parsePose("X_EF", o.X_EF);
  EngineOptions engine = o.engine;
  if (o.contact.enabled()) {
    VisualOptions model_meshes;
    if (!o.model.urdf.empty()) {
      model_meshes.urdf_dir = urdfDirOf(o.model.urdf);
    }
    model_meshes.search_path = defaultMeshSearchPath();
    const std::string source =
        o.model.urdf.empty() ? kBuiltinSource + o.model.builtin : o.model.urdf;
    engine.contact = makeContactModel(o.contact, *loaded.model, readModelUrdf(o.model), source,
                                      model_meshes, option_prefix);
  }
  Twin twin = [&] {
    try {
      return Twin(loaded.model, o.params, placement, loaded.q0, loaded.out_of_limits, engine);
    } catch (const OutOfLimitsError& e) {
      throw ConfigurationError(e.problem() + ": " + outOfLimitsFix());
    }
  }();
  try {
    // Beyond the stable step every step would be refused: say which options to change, as the
    // user types them (--I-main on the command line, I-main in a manifest).
    const ParameterNamer option = optionNamer(twinParameterTable());
    const ParameterNamer contact_option = optionNamer(contactOptionTable());
    twin.checkTimeStep(dt_s, [&](const std::string& field) {
      if (field == "dt") {  // "--dt", "dt" (a manifest), or the period of "--rate"
        const bool is_dt = dt_what.size() >= 2 && dt_what.compare(dt_what.size() - 2, 2, "dt") == 0;
        return is_dt ? dt_what : "dt (1 / " + dt_what + ")";
      }
      std::string named = option(field);
      if (named == field) named = contact_option(field);  // a contact parameter's field
      return named.compare(0, 2, "--") == 0 ? option_prefix + named.substr(2) : named;
    });
  } catch (const ParameterError& e) {
    throw ParameterError(dt_what + ": " + e.what());
  }
  return BuiltTwin{std::move(loaded), std::move(twin), engine.contact};
}

void printBuiltinModels(std::ostream& out) {
  for (const std::string& name : listBuiltinModels()) {
    out << "  " << name << "  " << getBuiltinModel(name).description << "\n";
  }
}

}  // namespace haptictwin::app
