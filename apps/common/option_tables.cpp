#include "option_tables.hpp"

#include <cmath>
#include <sstream>

#include "haptictwin/io/quote_input.hpp"

namespace haptictwin::app {

const OptionTable<ModelOptions>& modelOptionTable() {
  using M = ModelOptions;
  static const OptionTable<M> table = {
      enumEntry<M>("model", HT_MEMBER(M, builtin), "built-in robot model (see --list-models)",
                   listBuiltinModels()),
      pathOrNameEntry<M>("urdf", HT_MEMBER(M, urdf),
                         "URDF file to load instead of a built-in model"),
      pathOrNameEntry<M>("base", HT_MEMBER(M, base),
                         "base link of the chain (frame R); default: the URDF root"),
      pathOrNameEntry<M>(
          "tip", HT_MEMBER(M, tip),
          "tip link of the chain (frame E); default: the single leaf below the base"),
      numberEntry<M>("scale", HT_MEMBER(M, scale), kDimensionless,
                     "static scale of the robot (dimensionless; 0: the built-in model's "
                     "recommendation, 1 for a URDF file)"),
      textEntry<M>("q0", HT_MEMBER(M, q0),
                   "initial joint positions, comma separated, one per joint (after scaling); "
                   "default: the built-in home, else 0 or mid-range",
                   nullptr, "rad or m"),
      flagEntry<M>("clamp-initial", HT_MEMBER(M, clamp_initial),
                   "move initial positions outside the limits onto the limits instead of failing"),
  };
  return table;
}

const OptionTable<TwinParameters>& twinParameterTable() {
  using P = TwinParameters;
  static const OptionTable<P> table = {
      numberEntry<P>("m-main", HT_MEMBER(P, m_main_kg), "kg",
                     "artificial mass at the end effector E"),
      numberEntry<P>("I-main", HT_MEMBER(P, I_main_kgm2), "kg m^2",
                     "artificial isotropic rotational inertia at E"),
      numberEntry<P>("m-other", HT_MEMBER(P, m_other_kg), "kg",
                     "artificial mass of every other moving body, at its frame origin"),
      numberEntry<P>("I-other", HT_MEMBER(P, I_other_kgm2), "kg m^2",
                     "artificial isotropic rotational inertia of every other moving body"),
      numberEntry<P>("d-joint", HT_MEMBER(P, d_joint), "N m s/rad, or N s/m for prismatic joints",
                     "viscous joint friction"),
      numberEntry<P>("d-cart-p", HT_MEMBER(P, d_cart_p_Nspm), "N s/m",
                     "isotropic translational Cartesian friction at E"),
      numberEntry<P>("d-cart-theta", HT_MEMBER(P, d_cart_theta_Nmsprad), "N m s/rad",
                     "isotropic rotational Cartesian friction at E"),
      numberEntry<P>("max-force", HT_MEMBER(P, max_force_N), "N",
                     "a measured force above this is refused as absurd"),
      numberEntry<P>("max-moment", HT_MEMBER(P, max_moment_Nm), "N m",
                     "a measured moment above this is refused as absurd"),
  };
  return table;
}

namespace {

/// --engine: sets the kind of TwinOptions::engine (its settings keep their defaults).
OptionEntry<TwinOptions> engineKindEntry() {
  OptionEntry<TwinOptions> e = makeEntry<TwinOptions>(
      "engine", "engine.kind", kTextValue,
      "dynamics engine: simbody is the product, reference the paper's Algorithm 1 on KDL, for "
      "comparison",
      OptionKind::kEnum);
  for (const EngineKind kind : kEngineKinds) e.known.push_back(toString(kind));
  e.set = [known = e.known](TwinOptions& o, const std::string& t) {
    checkEnumOption(t, known);
    o.engine.kind = parseEngineKind(t);
  };
  e.get = [](const TwinOptions& o) { return std::string(toString(o.engine.kind)); };
  e.shown = e.get;
  return e;
}

}  // namespace

const OptionTable<TwinOptions>& twinOptionTable() {
  using T = TwinOptions;
  static const OptionTable<T> table = [] {
    const OptionTable<T> engine = {
        engineKindEntry(),
    };
    const OptionTable<T> placement = {
        textEntry<T>("X_HR", HT_MEMBER(T, X_HR),
                     "pose of the twin base R in the haptic robot base H: x,y,z,roll,pitch,yaw",
                     checkPoseText, "m, rad"),
        textEntry<T>("X_EF", HT_MEMBER(T, X_EF),
                     "pose of the haptic robot flange F in the twin end effector E: "
                     "x,y,z,roll,pitch,yaw",
                     checkPoseText, "m, rad"),
    };
    return concat(concat(concat(concat(project(modelOptionTable(), &T::model), engine),
                                project(twinParameterTable(), &T::params)),
                         placement),
                  project(contactOptionTable(), &T::contact));
  }();
  return table;
}

const OptionTable<HapticRobotParameters>& hapticRobotTable() {
  using R = HapticRobotParameters;
  static const OptionTable<R> table = [] {
    OptionTable<R> t = {
        numberEntry<R>("robot-frequency", HT_MEMBER(R, natural_frequency_hz), "Hz",
                       "natural frequency of the Cartesian tracking, per axis"),
        numberEntry<R>("robot-damping-ratio", HT_MEMBER(R, damping_ratio), kDimensionless,
                       "damping ratio of the Cartesian tracking (dimensionless)"),
        numberEntry<R>("robot-delay", HT_MEMBER(R, transport_delay_ms), "ms",
                       "transport delay of the setpoints"),
        numberEntry<R>("sensor-noise-force", HT_MEMBER(R, noise_force_N), "N",
                       "force/torque sensor: force noise, standard deviation per axis"),
        numberEntry<R>("sensor-noise-moment", HT_MEMBER(R, noise_moment_Nm), "N m",
                       "force/torque sensor: moment noise, standard deviation per axis"),
        countEntry<R>("sensor-seed", HT_MEMBER(R, seed), kDimensionless, "seed of the sensor noise",
                      0, ~0u),
    };
    OptionEntry<R> bias =
        makeEntry<R>("sensor-bias", "bias", "N, N m",
                     "force/torque sensor: constant bias fx,fy,fz,mx,my,mz", OptionKind::kNumbers);
    bias.set = [](R& r, const std::string& text) {
      const std::vector<double> v = parseNumbers("", text, 6);
      r.bias = Eigen::Map<const Vector6d>(v.data());
    };
    bias.get = [](const R& r) { return exactText(r.bias.data(), 6); };
    bias.shown = bias.get;
    t.insert(t.begin() + 5, bias);
    return t;
  }();
  return table;
}

const OptionTable<OperatorParameters>& operatorTable() {
  using H = OperatorParameters;
  static const OptionTable<H> table = {
      numberEntry<H>("hand-stiffness", HT_MEMBER(H, stiffness_Npm), "N/m",
                     "translational stiffness"),
      numberEntry<H>("hand-rot-stiffness", HT_MEMBER(H, stiffness_Nmprad), "N m/rad",
                     "rotational stiffness"),
      numberEntry<H>("hand-damping", HT_MEMBER(H, damping_Nspm), "N s/m", "translational damping"),
      numberEntry<H>("hand-rot-damping", HT_MEMBER(H, damping_Nmsprad), "N m s/rad",
                     "rotational damping"),
      limitEntry<H>("max-hand-force", HT_MEMBER(H, max_force_N), "N",
                    "force limit F_max of the hand; inf: none"),
      limitEntry<H>("max-hand-moment", HT_MEMBER(H, max_moment_Nm), "N m",
                    "moment limit M_max of the hand; inf: none"),
  };
  return table;
}

const OptionTable<HandMotionOptions>& handMotionTable() {
  using H = HandMotionOptions;
  static const OptionTable<H> table = [] {
    OptionEntry<H> waypoint = makeEntry<H>(
        "waypoint", "waypoints", "s, m, rad",
        "timed target, repeatable: t,dx,dy,dz,droll,dpitch,dyaw (offsets in H and about H's "
        "axes from the handle's start pose)",
        OptionKind::kList);
    waypoint.set = [](H& h, const std::string& t) {
      parseNumbers("", t, 7);  // refused here, not when the session starts
      h.waypoints.push_back(t);
    };
    waypoint.get = [](const H&) { return std::string(); };
    waypoint.shown = waypoint.get;
    waypoint.clear = [](H& h) { h.waypoints.clear(); };
    return OptionTable<H>{
        enumEntry<H>("target", HT_MEMBER(H, target), "what the hand follows",
                     {"waypoints", "random"}),
        waypoint,
        numberEntry<H>("random-amplitude", HT_MEMBER(H, random_amplitude_m), "m",
                       "random target: translation amplitude"),
        numberEntry<H>("random-rot-amplitude", HT_MEMBER(H, random_amplitude_rad), "rad",
                       "random target: rotation amplitude"),
        numberEntry<H>("random-bandwidth", HT_MEMBER(H, random_bandwidth_hz), "Hz",
                       "random target: highest frequency"),
        countEntry<H>("seed", HT_MEMBER(H, seed), kDimensionless, "random target: seed", 0, ~0u),
    };
  }();
  return table;
}

ReleaseTime parseReleaseTime(const std::string& text) {
  if (text == "never") return ReleaseTime::never();
  if (!text.empty() && text.back() == '%') {
    static const OptionRange kPercent{0.0, 100.0, false, false, "%"};
    return ReleaseTime::atFraction(parseNumberOption(text.substr(0, text.size() - 1), &kPercent) /
                                   100.0);
  }
  const double t = parseNumberOption(text, nullptr);
  if (t < 0.0) {
    throw std::invalid_argument(shortestText(t) +
                                " s is negative: give a time >= 0 s, never, or a percentage of "
                                "the duration such as 80%");
  }
  ReleaseTime r;
  r.time_s = t;
  return r;
}

double releaseTimeIn(const ReleaseTime& r, double duration_s) {
  if (r.fraction >= 0.0 && duration_s == 0.0) {
    throw std::invalid_argument("--release " + releaseText(r) +
                                ": a percentage of the duration needs a --duration; give a time "
                                "in s or never");
  }
  return r.resolve(duration_s);
}

std::string releaseText(const ReleaseTime& r) {
  if (r.fraction >= 0.0) return shortestText(r.fraction * 100.0) + "%";
  if (std::isinf(r.time_s)) return "never";
  return shortestText(r.time_s);
}

std::vector<double> parseLimitList(const std::string& text, const OptionRange* range) {
  std::vector<double> out;
  for (const std::string& token : splitList(text)) out.push_back(parseLimitOption(token, range));
  if (out.empty()) throw std::invalid_argument("no value in " + quoteInput(text));
  return out;
}

std::string exactText(const std::vector<double>& limits) {
  return exactText(limits.data(), limits.size());
}

}  // namespace haptictwin::app
