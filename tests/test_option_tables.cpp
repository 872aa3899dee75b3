// The option tables (apps/common/option_table*.hpp) are the one source of every option: each tool
// accepts every key of the tables of the structs it uses, the batch manifest accepts every key a
// job uses, each default reads back to itself, each key has a unit (or is marked dimensionless
// or text), a key means the same thing wherever it appears, and the docs name every key.
#include <gtest/gtest.h>

#include <boost/program_options.hpp>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "batch_job.hpp"
#include "closed_loop_app.hpp"
#include "device_sim_options.hpp"
#include "haptictwin/errors.hpp"
#include "node_app.hpp"
#include "option_tables.hpp"
#include "option_tables_node.hpp"
#include "option_tables_ros2.hpp"
#include "run_options.hpp"

namespace haptictwin {
namespace {

namespace po = boost::program_options;

// The keys of a table with the facts that must agree wherever the key appears.
struct KeyFacts {
  std::string unit;
  const app::OptionRange* range = nullptr;
};
template <class S>
std::map<std::string, KeyFacts> factsOf(const app::OptionTable<S>& table) {
  std::map<std::string, KeyFacts> out;
  for (const app::OptionEntry<S>& e : table) out[e.key] = {e.unit, e.range};
  return out;
}

// The keys of the shared tables; a key in two of them must have the same unit and range there.
std::map<std::string, KeyFacts> sharedKeys() {
  std::map<std::string, KeyFacts> all;
  for (const auto& part : {factsOf(app::twinOptionTable()), factsOf(app::hapticRobotTable()),
                           factsOf(app::operatorTable()), factsOf(app::handMotionTable()),
                           factsOf(app::nodeParameterTable())}) {
    for (const auto& [key, facts] : part) {
      const auto [it, inserted] = all.emplace(key, facts);
      if (!inserted) {
        EXPECT_EQ(facts.unit, it->second.unit) << key << " has two units";
        EXPECT_EQ(facts.range, it->second.range) << key << " has two ranges";
      }
    }
  }
  return all;
}

template <class S>
std::vector<std::string> keysOf(const app::OptionTable<S>& table) {
  return app::tableKeys(table);
}

void expectAccepts(const po::options_description& desc, const std::vector<std::string>& keys,
                   const std::string& tool) {
  for (const std::string& key : keys) {
    EXPECT_NE(desc.find_nothrow(key, false), nullptr) << tool << " lacks --" << key;
  }
}

std::vector<std::string> twinRobotHandKeys() {
  std::vector<std::string> keys = keysOf(app::twinOptionTable());
  for (const auto& more : {keysOf(app::hapticRobotTable()), keysOf(app::operatorTable())}) {
    keys.insert(keys.end(), more.begin(), more.end());
  }
  return keys;
}

TEST(OptionTables, EachToolAcceptsEveryKeyOfTheTablesItUses) {
  std::vector<std::string> simulated = twinRobotHandKeys();
  for (const std::string& k : keysOf(app::handMotionTable())) simulated.push_back(k);
  simulated.push_back("release");
  app::ClosedLoopScenario scenario;
  expectAccepts(app::describeScenario(scenario), simulated, "the closed-loop apps");
  app::NodeOptions node;
  const po::options_description node_desc = app::describeNode(node);
  expectAccepts(node_desc, simulated, "haptictwin-node");
  expectAccepts(node_desc, keysOf(app::nodeParameterTable()), "haptictwin-node");
  expectAccepts(node_desc, keysOf(app::ros2DeviceTable()), "haptictwin-node");
  // haptictwin-run: the twin and the scripted operator's release.
  app::RunOptions run;
  std::vector<std::string> run_keys = keysOf(app::twinOptionTable());
  run_keys.push_back("release");
  expectAccepts(app::describeRun(run), run_keys, "haptictwin-run");
  // The views, in every tool that opens them.
  const std::vector<std::string> view_keys = keysOf(app::viewOptionTable());
  expectAccepts(app::describeRun(run), view_keys, "haptictwin-run");
  expectAccepts(app::describeScenario(scenario), view_keys, "the closed-loop apps");
  expectAccepts(node_desc, view_keys, "haptictwin-node");
  // haptictwin-device-sim: the robot, the hand, its motion and release, the sensor reports, its
  // own options and the faults.
  app::DeviceSimOptions device;
  const po::options_description device_desc = app::describeDeviceSim(device);
  std::vector<std::string> device_keys = keysOf(app::hapticRobotTable());
  for (const auto& more : {keysOf(app::operatorTable()), keysOf(app::handMotionTable()),
                           keysOf(app::deviceSimTable()), keysOf(app::faultTable())}) {
    device_keys.insert(device_keys.end(), more.begin(), more.end());
  }
  device_keys.push_back("release");
  device_keys.push_back("sensor-reports");
  expectAccepts(device_desc, device_keys, "haptictwin-device-sim");
  // Each tool's own session options.
  expectAccepts(app::describeScenario(scenario), keysOf(app::scenarioSessionTable()),
                "the closed-loop apps");
  expectAccepts(node_desc, keysOf(app::nodeSessionTable()), "haptictwin-node");
  expectAccepts(app::describeRun(run), keysOf(app::runSessionTable()), "haptictwin-run");
  // The batch job uses the twin, the hand and the simulated robot: flags and manifest alike.
  expectAccepts(app::describeBatchJobFlags(), twinRobotHandKeys(), "haptictwin-batch");
  const std::vector<std::string> job_keys = app::jobOptionKeys();
  for (const std::string& key : twinRobotHandKeys()) {
    EXPECT_NE(std::find(job_keys.begin(), job_keys.end(), key), job_keys.end())
        << "the batch manifest lacks " << key;
  }
}

TEST(OptionTables, TheManifestAcceptsEveryKeyAtItsDefault) {
  const app::BatchJob defaults;
  for (const app::OptionEntry<app::BatchJob>& e : app::batchJobTable()) {
    const std::string text = e.get(defaults);
    if (text.empty()) continue;  // no default (a path): any text is taken
    app::BatchJob job;
    EXPECT_NO_THROW(app::setJobOption(job, e.key, text, "jobs.ini:3 [a]"))
        << e.key << " = " << text;
    EXPECT_EQ(e.get(job), text) << e.key;  // the default reads back to itself
  }
  app::BatchJob job;
  app::setJobOption(job, "max-force", "500", "jobs.ini:3 [a]");  // new in the batch tool
  EXPECT_EQ(job.twin.params.max_force_N, 500.0);
  app::setJobOption(job, "max-hand-force", "inf", "jobs.ini:3 [a]");  // as the closed loop reads
  EXPECT_TRUE(std::isinf(job.hand.max_force_N));
}

TEST(OptionTables, EveryKeyHasAUnitAndOneMeaning) {
  auto check = [](const auto& table, const std::string& name) {
    for (const auto& e : table) {
      EXPECT_FALSE(e.unit.empty()) << name << ": --" << e.key << " has no unit";
      EXPECT_FALSE(e.help.empty()) << name << ": --" << e.key << " has no help";
      EXPECT_FALSE(e.member.empty()) << name << ": --" << e.key << " names no member";
      if (e.kind == app::OptionKind::kNumber || e.kind == app::OptionKind::kLimit) {
        EXPECT_NE(e.unit, app::kTextValue) << name << ": --" << e.key;
        // A number without a range in option_ranges would take any finite value, unless a check
        // after the parse bounds it: dt (checkControlPeriod: [kMinControlPeriod_s, max_dt]),
        // a session's duration (sessionDurationEntry, countSteps) and settle (checkJob).
        static const std::set<std::string> kCheckedAfterTheParse = {"dt", "duration", "settle"};
        if (!kCheckedAfterTheParse.count(e.key)) {
          EXPECT_NE(e.range, nullptr) << name << ": --" << e.key << " has no accepted range";
        }
      }
    }
  };
  check(app::twinOptionTable(), "twin");
  check(app::hapticRobotTable(), "robot");
  check(app::operatorTable(), "hand");
  check(app::handMotionTable(), "motion");
  check(app::nodeParameterTable(), "node");
  check(app::batchJobTable(), "batch");
  check(app::scenarioHandTable(), "closed loop");
  check(app::viewOptionTable(), "views");
  check(app::deviceSimTable(), "device-sim");
  check(app::faultTable(), "faults");
  check(app::runSessionTable(), "run");
  check(app::scenarioSessionTable(), "closed-loop session");
  check(app::nodeSessionTable(), "node session");
  check(app::ros2DeviceTable(), "ROS 2 device");
  // A key the batch job or the closed loop shares with the tables has the same unit and range.
  const std::map<std::string, KeyFacts> shared = sharedKeys();
  for (const auto& [key, facts] : factsOf(app::batchJobTable())) {
    const auto it = shared.find(key);
    if (it == shared.end()) continue;
    EXPECT_EQ(facts.unit, it->second.unit) << key;
    EXPECT_EQ(facts.range, it->second.range) << key;
  }
  for (const auto& [key, facts] : factsOf(app::deviceSimTable())) {  // rate: as the node's
    const auto it = shared.find(key);
    if (it == shared.end()) continue;
    EXPECT_EQ(facts.unit, it->second.unit) << key;
    EXPECT_EQ(facts.range, it->second.range) << key;
  }
  for (const auto& [key, facts] : factsOf(app::scenarioHandTable())) {
    const auto it = shared.find(key);
    if (it == shared.end()) continue;  // release: a ReleaseTime of the session
    EXPECT_EQ(facts.unit, it->second.unit) << key;
    EXPECT_EQ(facts.range, it->second.range) << key;
  }
}

TEST(OptionTables, MakeTwinNamesAParameterByItsOption) {
  app::TwinOptions o;
  o.params.m_main_kg = -1.0;  // set past the option's range check, as an API user could
  try {
    app::makeTwin(o, 1e-3, "--dt");
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_EQ(std::string(e.what()), "--m-main -1 kg: must be positive and finite");
  }
  EXPECT_THROW(app::makeTwin(o, 1e-3, "--dt"), ParameterError);
  try {
    o.params.validate();  // a library user sees the field
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_EQ(std::string(e.what()), "twin parameter m_main_kg -1 kg: must be positive and finite");
  }
}

TEST(OptionTables, MakeTwinNamesTheOptionsThatMakeAStepStable) {
  const app::TwinOptions o;  // the Panda, paper parameters: stable up to about 7 ms
  const auto refusal = [&o](double dt, const std::string& what, const std::string& prefix) {
    try {
      app::makeTwin(o, dt, what, prefix);
    } catch (const ParameterError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string inertia =
      "or raise the artificial inertia (--I-main 0.03 kg m^2, --I-other 0.006 kg m^2, --m-main "
      "30 kg, --m-other 6 kg), or lower --d-joint 0.8";
  const std::string run = refusal(0.05, "--dt", "--");
  EXPECT_EQ(run.rfind("--dt: time step dt = 0.05 s exceeds the stable time step", 0), 0u) << run;
  EXPECT_NE(run.find("damped mostly by --d-joint): use --dt "), std::string::npos) << run;
  EXPECT_NE(run.find(" s or less (a rate of "), std::string::npos) << run;
  EXPECT_NE(run.find(inertia), std::string::npos) << run;
  EXPECT_EQ(run.find("_kg"), std::string::npos) << run;  // no C++ field
  // The node's dt is 1 / --rate; a manifest names its keys.
  EXPECT_NE(refusal(0.01, "--rate", "--").find("use dt (1 / --rate) "), std::string::npos);
  const std::string job = refusal(0.05, "dt", "");
  EXPECT_NE(job.find("use dt "), std::string::npos) << job;
  EXPECT_NE(job.find("(I-main 0.03 kg m^2, I-other"), std::string::npos) << job;
}

TEST(OptionTables, TheEngineKeySetsTheKindAndMakeTwinPassesTheEngineOptions) {
  app::TwinOptions o;
  EXPECT_EQ(o.engine.kind, EngineKind::kSimbody);
  app::setOption(app::twinOptionTable(), o, "engine", "reference", "jobs.ini:3 [a]");
  EXPECT_EQ(o.engine.kind, EngineKind::kReference);
  EXPECT_STREQ(app::makeTwin(o, 1e-3, "--dt").twin.getEngine().getName(), "reference");
  app::TwinOptions simbody;
  simbody.engine.simbody.pgs_max_iterations = 0;  // the Simbody settings reach the engine
  EXPECT_THROW(app::makeTwin(simbody, 1e-3, "--dt"), ParameterError);
  EXPECT_THROW(app::setOption(app::twinOptionTable(), o, "engine", "ode", "x"),
               std::invalid_argument);
  for (const EngineKind kind : kEngineKinds) {  // every kind the library has, by its name
    app::setOption(app::twinOptionTable(), o, "engine", toString(kind), "x");
    EXPECT_EQ(o.engine.kind, kind) << toString(kind);
  }
}

TEST(OptionTables, ReleaseHasOneParser) {
  EXPECT_TRUE(std::isinf(app::parseReleaseTime("never").resolve(10.0)));
  EXPECT_EQ(app::parseReleaseTime("80%").resolve(10.0), 8.0);
  EXPECT_EQ(app::parseReleaseTime("2.5").resolve(10.0), 2.5);
  for (const char* bad : {"-1", "nan", "120%", "soon", ""}) {
    EXPECT_THROW(app::parseReleaseTime(bad), std::invalid_argument) << bad;
  }
  EXPECT_EQ(app::releaseText(app::parseReleaseTime("80%")), "80%");
}

TEST(OptionTables, ABoolWithAValueReadsWhatBoostRead) {
  // --plot and --realtime were Boost bool values: every spelling that worked still does.
  for (const char* yes : {"true", "1", "yes", "on"}) EXPECT_TRUE(app::parseBoolValueOption(yes));
  for (const char* no : {"false", "0", "no", "off"}) EXPECT_FALSE(app::parseBoolValueOption(no));
  EXPECT_THROW(app::parseBoolValueOption("maybe"), std::invalid_argument);
  app::RunOptions run;
  po::variables_map vm;
  const char* argv[] = {"haptictwin-run", "--plot", "0", "-o", "x.csv"};
  po::store(po::parse_command_line(5, argv, app::describeRun(run)), vm);
  po::notify(vm);
  EXPECT_FALSE(run.plot);
  EXPECT_EQ(run.output, "x.csv");  // -o: the short name of --output
}

template <class S>
const app::OptionEntry<S>& entryOf(const app::OptionTable<S>& table, const std::string& key) {
  const app::OptionEntry<S>* e = app::findEntry(table, key);
  if (e == nullptr) throw std::logic_error("no entry " + key);
  return *e;
}

TEST(OptionTables, ASessionKeyHasOneEntryPerMeaning) {
  // key-file, realtime and the served duration: one entry for the node and the device process.
  for (const char* key : {"key-file", "realtime", "duration"}) {
    const auto& node = entryOf(app::nodeSessionTable(), key);
    const auto& device = entryOf(app::deviceSimTable(), key);
    EXPECT_EQ(node.unit, device.unit) << key;
    EXPECT_EQ(node.range, device.range) << key;
    EXPECT_EQ(node.kind, device.kind) << key;
  }
  EXPECT_EQ(entryOf(app::nodeSessionTable(), "key-file").help,
            entryOf(app::deviceSimTable(), "key-file").help);
  // dt and the scripted session's duration: one entry for haptictwin-run and the closed loop.
  for (const char* key : {"dt", "duration"}) {
    const auto& run = entryOf(app::runSessionTable(), key);
    const auto& loop = entryOf(app::scenarioSessionTable(), key);
    EXPECT_EQ(run.unit, loop.unit) << key;
    EXPECT_EQ(run.range, loop.range) << key;
  }
  EXPECT_EQ(entryOf(app::runSessionTable(), "dt").help,
            entryOf(app::scenarioSessionTable(), "dt").help);
  // `duration` means two things: 0 runs until a signal in a served session and is refused (> 0)
  // in a scripted one; each entry's help says which.
  app::NodeOptions node;
  EXPECT_NO_THROW(entryOf(app::nodeSessionTable(), "duration").set(node, "0"));
  EXPECT_NE(entryOf(app::nodeSessionTable(), "duration").help.find("0: run until SIGINT"),
            std::string::npos);
  EXPECT_NE(entryOf(app::runSessionTable(), "duration").help.find("> 0"), std::string::npos);
  // The scripted duration is refused by its entry, the one check (so a config line is named
  // with it).
  app::RunOptions run;
  EXPECT_THROW(entryOf(app::runSessionTable(), "duration").set(run, "0"), std::invalid_argument);
  EXPECT_THROW(entryOf(app::nodeSessionTable(), "duration").set(node, "-1"), std::invalid_argument);
}

std::string readDoc(const std::string& name) {
  std::ifstream in(std::string(HAPTICTWIN_SOURCE_DIR) + "/docs/" + name);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(OptionTables, TheDocsNameEveryKey) {
  const std::string batch = readDoc("batch.md"), limits = readDoc("limits.md");
  ASSERT_FALSE(batch.empty());
  for (const std::string& key : app::jobOptionKeys()) {
    EXPECT_NE(batch.find("`" + key + "`"), std::string::npos) << "docs/batch.md lacks " << key;
  }
  auto ranged = [&](const auto& table) {
    for (const auto& e : table) {
      if (e.range == nullptr) continue;
      const bool named = limits.find("`" + e.key + "`") != std::string::npos ||
                         limits.find("`--" + e.key + "`") != std::string::npos;
      EXPECT_TRUE(named) << "docs/limits.md lacks the range of " << e.key;
    }
  };
  // The session tables: every key, ranged or not.
  auto every = [&](const auto& table) {
    for (const auto& e : table) {
      const bool named = limits.find("`" + e.key + "`") != std::string::npos ||
                         limits.find("`--" + e.key + "`") != std::string::npos;
      EXPECT_TRUE(named) << "docs/limits.md does not name " << e.key;
    }
  };
  every(app::runSessionTable());
  every(app::scenarioSessionTable());
  every(app::nodeSessionTable());
  every(app::deviceSimTable());
  every(app::faultTable());
  ranged(app::batchJobTable());
  ranged(app::handMotionTable());
  ranged(app::nodeParameterTable());
  ranged(app::scenarioHandTable());
  ranged(app::viewOptionTable());
  ranged(app::deviceSimTable());
  ranged(app::faultTable());
  ranged(app::runSessionTable());
  ranged(app::scenarioSessionTable());
  ranged(app::nodeSessionTable());
  ranged(app::ros2DeviceTable());
}

}  // namespace
}  // namespace haptictwin
