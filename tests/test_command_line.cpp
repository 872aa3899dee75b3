// The one parse of every tool's options (command_line.hpp), driven with argv arrays and config
// texts: no abbreviation, "did you mean" for options, keys and enumerated values, config files
// named by file:line, the layers' precedence, the closed-loop apps' paired limit lists, and
// "(see --help)" on what the user typed.
#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "app_test_support.hpp"
#include "batch_job.hpp"
#include "batch_manifest.hpp"
#include "closed_loop_app.hpp"
#include "command_line.hpp"
#include "device_sim_options.hpp"
#include "node_app.hpp"
#include "run_options.hpp"
#include "test_support.hpp"

namespace haptictwin {
namespace {

namespace po = boost::program_options;

using test::argvOf;
using test::commandLineError;
using test::nodeErrorFor;

// haptictwin-run's parse (parseAppOptions with describeRun); `run` receives the options.
std::string runError(const std::vector<std::string>& args, app::RunOptions& run) {
  const po::options_description desc = app::describeRun(run);
  const std::vector<const char*> argv = argvOf(args);
  return commandLineError([&] {
    po::variables_map vm;
    std::ostringstream out;
    app::parseAppOptions(static_cast<int>(argv.size()), argv.data(), desc, "config", "", "", "", vm,
                         out);
  });
}
std::string runError(const std::vector<std::string>& args) {
  app::RunOptions run;
  return runError(args, run);
}

// A closed-loop app's parse (parseScenario) with `builtin` as its built-in scenario.
std::string scenarioError(const std::vector<std::string>& args, const std::string& builtin,
                          app::ClosedLoopScenario& s,
                          const std::string& source = app::kBuiltinConfigSource) {
  const std::vector<const char*> argv = argvOf(args);
  return commandLineError([&] {
    std::ostringstream out;
    app::parseScenario(static_cast<int>(argv.size()), argv.data(), builtin, s, out, "", source);
  });
}

std::string deviceSimError(const std::vector<std::string>& args) {
  const std::vector<const char*> argv = argvOf(args);
  return commandLineError([&] {
    app::DeviceSimOptions o;
    std::ostringstream out;
    app::parseDeviceSimOptions(static_cast<int>(argv.size()), argv.data(), o, out);
  });
}

// haptictwin-batch's job flags through the shared parse.
std::string batchError(const std::vector<std::string>& args) {
  const po::options_description desc = app::describeBatchJobFlags();
  const std::vector<const char*> argv = argvOf(args);
  return commandLineError([&] {
    po::variables_map vm;
    app::parseCommandLine(static_cast<int>(argv.size()), argv.data(), desc, vm);
  });
}

std::string writeFile(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string readPanda() {
  return test::readFile(std::string(HAPTICTWIN_SOURCE_DIR) + "/apps/panda/panda.ini");
}

TEST(CommandLine, AnAbbreviationIsRefusedNamingTheOptionItLooksLike) {
  // Boost's default style took --dur for --duration.
  EXPECT_EQ(runError({"--dur", "5"}), "unrecognised option '--dur'; did you mean '--duration'?");
  EXPECT_EQ(runError({"--duration", "5"}), "");
}

TEST(CommandLine, EveryToolNamesTheClosestOptionToATypo) {
  const std::string hint = "unrecognised option '--duraton'; did you mean '--duration'?";
  EXPECT_EQ(runError({"--duraton", "5"}), hint);
  EXPECT_EQ(runError({"--duraton=5"}),
            "unrecognised option '--duraton=5'; did you mean "
            "'--duration'?");
  app::ClosedLoopScenario s;
  EXPECT_EQ(scenarioError({"--duraton", "5"}, "", s), hint);
  EXPECT_EQ(nodeErrorFor({"--duraton", "5"}), hint);
  EXPECT_EQ(deviceSimError({"--duraton", "5"}), hint);
  EXPECT_EQ(batchError({"--modle", "panda"}),
            "unrecognised option '--modle'; did you mean '--model'?");
  // Nothing close: the message alone.
  EXPECT_EQ(runError({"--zzzzzzzz"}), "unrecognised option '--zzzzzzzz'");
}

TEST(CommandLine, ACommandLineErrorPointsToHelpOtherErrorsKeepTheirText) {
  EXPECT_EQ(app::describeFailure(app::CommandLineError("--x: bad")), "--x: bad (see --help)");
  EXPECT_EQ(app::describeFailure(po::unknown_option("--x")),
            "unrecognised option '--x' (see --help)");
  EXPECT_EQ(app::describeFailure(std::runtime_error("robot.urdf: no such file")),
            "robot.urdf: no such file");
  // A value refused by its option and a check after the parse are command-line errors too.
  EXPECT_EQ(nodeErrorFor({"--rate", "0"}).rfind("--rate: ", 0), 0u);
  EXPECT_EQ(nodeErrorFor({"--device", "tcp:1"}),
            "--device: 'tcp:1' (known: simulated, udp:HOST:PORT, ros2)");
  EXPECT_NE(deviceSimError({"--release", "50%"}).find("--release 50%"), std::string::npos);
}

TEST(CommandLine, AnEnumeratedValueNamesTheClosestAllowedOne) {
  EXPECT_EQ(runError({"--profile", "pus"}),
            "--profile: 'pus' (known: tour, push, zero); did you mean 'push'?");
  EXPECT_EQ(runError({"--model", "pandaa"}),
            "--model: 'pandaa' (known: excavator, panda, scara, ur16e); did you mean 'panda'?");
  EXPECT_NE(runError({"--engine", "simbdy"}).find("did you mean 'simbody'?"), std::string::npos);
  app::ClosedLoopScenario s;
  EXPECT_NE(scenarioError({"--target", "randon"}, "", s).find("did you mean 'random'?"),
            std::string::npos);
  EXPECT_NE(deviceSimError({"--sensor-reports", "aplied"}).find("did you mean 'applied'?"),
            std::string::npos);
  app::BatchJob job;
  try {
    app::setJobOption(job, "interpolation", "lineer", "jobs.ini:2 [a]");
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'linear'?"), std::string::npos) << e.what();
  }
}

TEST(CommandLine, AConfigFileTypoNamesTheFileTheLineAndTheClosestKey) {
  const std::string dir = test::tempDir("config-typo");
  const std::string ini = writeFile(dir, "session.ini", "model = scara\nduraton = 3\n");
  EXPECT_EQ(runError({"--config", ini}),
            dir + "/session.ini:2: unknown key 'duraton'; did you mean 'duration'?");
  // A bad value: file:line, the key and the value, then what is accepted.
  const std::string bad = writeFile(dir, "bad.ini", "# comment\nm-main = -1\n");
  EXPECT_EQ(runError({"--config", bad}).rfind(dir + "/bad.ini:2: m-main = -1: -1 kg is outside", 0),
            0u)
      << runError({"--config", bad});
  const std::string zero = writeFile(dir, "zero.ini", "duration = 0\n");
  EXPECT_EQ(runError({"--config", zero}), dir + "/zero.ini:1: duration = 0: 0 s: must be > 0 s");
  // A value Boost's own type refuses (a switch): named as well.
  const std::string flag = writeFile(dir, "flag.ini", "clamp-initial = maybe\n");
  EXPECT_EQ(runError({"--config", flag}).rfind(dir + "/flag.ini:1: clamp-initial = maybe: ", 0), 0u)
      << runError({"--config", flag});
  // The same on the command line names the option as typed.
  EXPECT_EQ(runError({"--m-main", "-1"}).rfind("--m-main: -1 kg is outside", 0), 0u);
}

TEST(CommandLine, AConfigKeyGivenTwiceIsRefusedNamingBothLinesARepeatableOneIsNot) {
  const std::string dir = test::tempDir("config-twice");
  const std::string ini = writeFile(dir, "twice.ini", "duration = 3\n\nduration = 4\n");
  EXPECT_EQ(runError({"--config", ini}), dir +
                                             "/twice.ini:3: 'duration' is already set at line 1; "
                                             "a key may appear once (remove one of the lines)");
  app::ClosedLoopScenario s;
  const std::string waypoints =
      writeFile(dir, "waypoints.ini", "waypoint = 0,0,0,0,0,0,0\nwaypoint = 1,0.1,0,0,0,0,0\n");
  EXPECT_EQ(scenarioError({"--config", waypoints}, "", s), "");
  EXPECT_EQ(s.motion.waypoints.size(), 2u);
  // A bad one of them names its lines and the value.
  const std::string bad = writeFile(dir, "badwp.ini", "waypoint = 0,0,0,0,0,0,0\nwaypoint = 1,2\n");
  app::ClosedLoopScenario t;
  const std::string error = scenarioError({"--config", bad}, "", t);
  EXPECT_EQ(error.rfind(dir + "/badwp.ini:1,2: waypoint: ", 0), 0u) << error;
  EXPECT_NE(error.find("'1,2'"), std::string::npos) << error;
}

TEST(CommandLine, AConfigFileHasTheManifestsGrammar) {
  const std::string dir = test::tempDir("config-grammar");
  app::RunOptions run;
  // A comment after a number is cut; a '#' inside a value (no blank before it) is kept.
  const std::string ok = writeFile(
      dir, "ok.ini", "\xEF\xBB\xBF; comment\r\nduration = 1.5 # s\r\noutput = runs/#3.csv\r\n");
  EXPECT_EQ(runError({"--config", ok}, run), "");
  EXPECT_EQ(run.duration_s, 1.5);
  EXPECT_EQ(run.output, "runs/#3.csv");
  // After a path, a comment is refused rather than cut (the manifest's rule).
  const std::string path = writeFile(dir, "path.ini", "output = take #3.csv\n");
  EXPECT_NE(runError({"--config", path}).find("path.ini:1: 'output' = 'take' is followed by a '#'"),
            std::string::npos)
      << runError({"--config", path});
  EXPECT_NE(
      runError({"--config", path}).find("(a value of output that contains \" #\" cannot be given)"),
      std::string::npos);
  const std::string section = writeFile(dir, "section.ini", "[run]\nduration = 1\n");
  EXPECT_EQ(runError({"--config", section})
                .rfind(dir + "/section.ini:1: a config file has no "
                             "sections",
                       0),
            0u);
  const std::string noeq = writeFile(dir, "noeq.ini", "duration 1\n");
  EXPECT_EQ(commandLineError([&] {
              try {
                runError({"--config", noeq});
              } catch (const std::runtime_error& e) {
                throw app::CommandLineError(e.what());
              }
            }),
            dir + "/noeq.ini:1: expected key = value, got 'duration 1'");
}

// Every tool's option descriptions, each named, for the tests that check every option.
struct ToolOptions {
  app::RunOptions run;
  app::ClosedLoopScenario scenario;
  app::NodeOptions node;
  app::DeviceSimOptions device;
  std::vector<std::pair<std::string, po::options_description>> descs() {
    return {{"haptictwin-run", app::describeRun(run)},
            {"the closed-loop apps", app::describeScenario(scenario)},
            {"haptictwin-node", app::describeNode(node)},
            {"haptictwin-device-sim", app::describeDeviceSim(device)},
            {"haptictwin-batch", app::describeBatchJobFlags()}};
  }
};

// The text of `key` in vm ("" when absent or not text).
std::string storedText(const po::variables_map& vm, const std::string& key) {
  if (!vm.count(key)) return "";
  const std::string* text = boost::any_cast<std::string>(&vm[key].value());
  return text ? *text : "";
}

TEST(CommandLine, ABoolOptionAloneMeansTrueInEveryTool) {
  ToolOptions tools;
  std::set<std::string> bools;
  for (auto& [tool, desc] : tools.descs()) {
    for (const auto& d : desc.options()) {
      if (!app::isBoolValue(*d)) continue;
      const std::string key = d->long_name();
      bools.insert(key);
      for (const auto& [args, value] :
           std::vector<std::pair<std::vector<std::string>, std::string>>{
               {{"--" + key}, "true"},
               {{"--" + key, "false"}, "false"},
               {{"--" + key, "true"}, "true"},
               {{"--" + key + "=false"}, "false"}}) {
        const std::vector<std::string>& all = args;
        const std::vector<const char*> argv = argvOf(all);
        po::variables_map vm;
        EXPECT_NO_THROW(app::parseCommandLine(static_cast<int>(argv.size()), argv.data(), desc, vm))
            << tool << ": " << all.back();
        EXPECT_EQ(storedText(vm, key), value) << tool << ": " << all.back();
      }
    }
  }
  // Every bool option of the tables is one (a switch or a bool with a value).
  for (const char* key : {"clamp-initial", "plot", "plots", "realtime"}) {
    EXPECT_TRUE(bools.count(key)) << "--" << key << " is not a bool option";
  }
  // The q0 hint's fix, as typed.
  EXPECT_EQ(batchError({"--input", "sw.csv", "--clamp-initial"}), "");
  app::RunOptions run;
  EXPECT_EQ(runError({"--clamp-initial", "--duration", "1"}, run), "");
  EXPECT_EQ(runError({"--clamp-initial", "false", "--duration", "1"}, run), "");
}

TEST(CommandLine, ACommentAfterAValueIsCutUnlessTheValueIsAPathOrAName) {
  // A value for each key without a default (the others are given their default).
  const std::map<std::string, std::string> kSample = {{"q0", "0"},
                                                      {"serve", "8080"},
                                                      {"bind", "127.0.0.1:0"},
                                                      {"listen", "127.0.0.1:0"},
                                                      {"waypoint", "0,0,0,0,0,0,0"},
                                                      {"config", "a.ini"},
                                                      {"ros2-domain", "7"}};
  std::set<std::string> kPathsAndNames = {
      "input", "output",     "summary",  "wrench-log", "urdf",    "base",  "tip",
      "name",  "output-dir", "key-file", "mesh-path",  "web-dir", "config"};
  // The work cell (docs/contact.md): a file and a list of links.
  kPathsAndNames.insert({"scene", "contact-links"});
  // The haptic robot's model (the ROS 2 device's FK, the reach check): as --urdf, --base, --tip.
  kPathsAndNames.insert({"haptic-robot", "haptic-robot-base-link", "haptic-robot-flange-link"});
  ToolOptions tools;
  for (auto& [tool, tool_desc] : tools.descs()) {
    auto& desc = tool_desc;  // a lambda below refers to it: C++17 cannot capture a binding
    po::variables_map defaults;
    po::store(po::parsed_options(&desc), defaults);
    for (const auto& d : desc.options()) {
      const std::string key = d->long_name();
      if (key == "help") continue;
      std::string value = storedText(defaults, key);
      if (value.empty() && kSample.count(key)) value = kSample.at(key);
      if (value.empty() && app::isBoolValue(*d)) value = "true";
      if (value.empty()) value = "x";  // a path or a name (no default)
      std::istringstream in(key + " = " + value + "  # a comment\n");
      po::variables_map vm;
      app::OptionOrigins origins;
      const std::string error = commandLineError([&] {
        app::storeConfig(in, "c.ini", 1, desc, vm, origins);
        if (key != "config") app::notifyOptions(desc, vm, origins);
      });
      if (kPathsAndNames.count(key) && key != "config") {
        EXPECT_NE(error.find("is followed by a '#'"), std::string::npos)
            << tool << ": " << key << ": " << error;
      } else {
        EXPECT_EQ(error, "") << tool << ": " << key << " = " << value;
        if (vm.count(key) && storedText(vm, key) != "") {
          EXPECT_EQ(storedText(vm, key), value) << tool << ": " << key;
        }
      }
    }
  }
}

TEST(CommandLine, TheCommandLineWinsOverTheConfigWhichWinsOverTheBuiltInScenario) {
  const std::string dir = test::tempDir("config-layers");
  const std::string builtin = "name = built\nduration = 9\nseed = 3\n";
  const std::string ini = writeFile(dir, "my.ini", "duration = 4\nseed = 5\n");
  app::ClosedLoopScenario s;
  EXPECT_EQ(scenarioError({"--config", ini, "--seed", "6"}, builtin, s), "");
  EXPECT_EQ(s.name, "built");
  EXPECT_EQ(s.duration_s, 4.0);
  EXPECT_EQ(s.motion.seed, 6u);
}

TEST(CommandLine, AForceListOnAHigherLayerReplacesTheMomentsOfEveryLowerLayer) {
  // README: single options override the scenario; panda.ini lists 4 forces and 4 moments.
  app::ClosedLoopScenario s;
  EXPECT_EQ(scenarioError({"--max-hand-force", "15"}, readPanda(), s), "");
  EXPECT_EQ(s.max_forces, std::vector<double>{15.0});
  EXPECT_EQ(s.max_moments, std::vector<double>{std::numeric_limits<double>::infinity()});
  // Both on the command line: both taken.
  app::ClosedLoopScenario both;
  EXPECT_EQ(
      scenarioError({"--max-hand-force", "15", "--max-hand-moment", "1.5"}, readPanda(), both), "");
  EXPECT_EQ(both.max_moments, std::vector<double>{1.5});
  // Moments of a lower layer are replaced even when they could pair: one for all, as the
  // excavator's scenario gives, and 4 for 4 forces on the Panda (not the built-in 1,2,4,inf).
  const double inf = std::numeric_limits<double>::infinity();
  app::ClosedLoopScenario one;
  EXPECT_EQ(scenarioError({"--max-hand-force", "10,20"},
                          "max-hand-force = 40\nmax-hand-moment = 5\n", one),
            "");
  EXPECT_EQ(one.max_moments, (std::vector<double>{inf, inf}));
  app::ClosedLoopScenario four;
  EXPECT_EQ(scenarioError({"--max-hand-force", "5,10,15,20"}, readPanda(), four), "");
  EXPECT_EQ(four.max_moments, (std::vector<double>{inf, inf, inf, inf}));
  app::ClosedLoopScenario three;
  EXPECT_EQ(scenarioError({"--max-hand-force", "5,10,15"}, readPanda(), three), "");
  EXPECT_EQ(three.max_moments, (std::vector<double>{inf, inf, inf}));
  // On the same layer, the moments are kept.
  app::ClosedLoopScenario same;
  EXPECT_EQ(scenarioError({}, "max-hand-force = 40, 50\nmax-hand-moment = 5\n", same), "");
  EXPECT_EQ(same.max_moments, (std::vector<double>{5.0, 5.0}));
  // From a --config file over the built-in scenario: the same rule.
  const std::string dir = test::tempDir("config-limits");
  app::ClosedLoopScenario config;
  EXPECT_EQ(scenarioError({"--config", writeFile(dir, "f.ini", "max-hand-force = 15, 30\n")},
                          readPanda(), config),
            "");
  EXPECT_EQ(config.max_moments.size(), 2u);
}

TEST(CommandLine, LimitListsThatCannotPairSayWhatToType) {
  app::ClosedLoopScenario s;
  // The built-in scenario is cited by its file, which the user can open.
  EXPECT_EQ(scenarioError({"--max-hand-moment", "1,2"}, readPanda(), s, "apps/panda/panda.ini"),
            "--max-hand-moment: 2 values (from the command line) for 4 force limits "
            "(--max-hand-force, from apps/panda/panda.ini:13: max-hand-force = 10, 20, 40, inf): "
            "give 4 moment limits, one per force limit, or 1 for all");
  app::ClosedLoopScenario t;
  EXPECT_NE(scenarioError({"--max-hand-force", "1,2,3", "--max-hand-moment", "1,2"}, "", t)
                .find("give 3 moment limits"),
            std::string::npos);
}

TEST(CommandLine, AManifestKeyTypoNamesTheClosestKey) {
  std::istringstream in("[a]\ninput = x.csv\nmodle = panda\n");
  try {
    app::readManifest(in, "jobs.ini");
    ADD_FAILURE() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "jobs.ini:3 [a]: unknown key 'modle'; did you mean 'model'?");
  }
}

TEST(CommandLine, AddressesAndPosesAreRefusedAtTheParseNamingTheOption) {
  // They were parsed when the session started, so the message did not point to --help.
  EXPECT_EQ(nodeErrorFor({"--device", "udp:nohost"}),
            "--device: expected HOST:PORT with a port in 0..65535, got 'nohost'");
  EXPECT_EQ(nodeErrorFor({"--device", "udp:127.0.0.1:1", "--bind", "5"}),
            "--bind: expected HOST:PORT with a port in 0..65535, got '5'");
  EXPECT_EQ(nodeErrorFor({"--sim-start-offset", "1,2"}),
            "--sim-start-offset: expected 6 numbers, got 2 in '1,2'");
  // An offset or a start pose has the placements' bound: one check of every pose option.
  EXPECT_EQ(nodeErrorFor({"--sim-start-offset", "3e6,0,0,0,0,0"}),
            "--sim-start-offset: x, y, z is 3e+06 m from the origin, beyond 1e+06 m");
  EXPECT_EQ(deviceSimError({"--listen", "nohost"}),
            "--listen: expected HOST:PORT with a port in 0..65535, got 'nohost'");
  // A rate below the twin's longest step says what to give, not a C++ field (max_dt).
  EXPECT_EQ(nodeErrorFor({"--rate", "5", "--watchdog", "1", "--cutoff", "1"}),
            "--rate: 5 Hz is a step of 0.2 s, longer than the twin's longest step (0.1 s): give "
            "--rate 10 Hz or more");
  // A low-pass cutoff the loop cannot represent (at or above its Nyquist frequency).
  EXPECT_EQ(nodeErrorFor({"--cutoff", "600"}),
            "--cutoff 600 Hz must be below half the loop rate (500 Hz at --rate 1000 Hz): give "
            "--cutoff below 500 Hz, or 0 to turn the low-pass off");
  EXPECT_EQ(nodeErrorFor({"--cutoff", "200", "--rate", "400"}),
            "--cutoff 200 Hz must be below half the loop rate (200 Hz at --rate 400 Hz): give "
            "--cutoff below 200 Hz, or 0 to turn the low-pass off");
  // The default cutoff (50 Hz) at a rate of 100 Hz or less: the message says what to type.
  EXPECT_EQ(nodeErrorFor({"--rate", "100"}),
            "--cutoff 50 Hz must be below half the loop rate (50 Hz at --rate 100 Hz): give "
            "--cutoff below 50 Hz, or 0 to turn the low-pass off");
  // Limits name the options, never a C++ field.
  EXPECT_EQ(nodeErrorFor({"--saturate-force", "3000"}),
            "--reject-force 1000 N must be above --saturate-force 3000 N");
  // A batch flag is named as typed, not as a manifest line.
  app::BatchJob job;
  try {
    app::setJobOption(job, "kind", "target", "--kind");
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "--kind: 'target' (known: wrench-log, target-path); did you mean 'target-path'?");
  }
}

TEST(CommandLine, TheNodeDocsConfigExampleParsesAsWritten) {
  // docs/node.md's node.ini, with its trailing comments.
  const std::string doc = test::readFile(std::string(HAPTICTWIN_SOURCE_DIR) + "/docs/node.md");
  const std::size_t begin = doc.find("# node.ini\n");
  ASSERT_NE(begin, std::string::npos);
  const std::string ini = doc.substr(begin, doc.find("```", begin) - begin);
  const std::string path = writeFile(test::tempDir("node-doc"), "node.ini", ini);
  const std::vector<std::string> args = {"--config", path};
  const std::vector<const char*> argv = argvOf(args);
  app::NodeOptions o;
  std::ostringstream out;
  ASSERT_TRUE(app::parseNodeOptions(static_cast<int>(argv.size()), argv.data(), o, out));
  EXPECT_EQ(o.node.rate_hz, 500.0);
  EXPECT_EQ(o.device, "udp:192.168.1.20:47000");
  EXPECT_EQ(o.settings.at("cutoff"), "20");
  EXPECT_EQ(o.settings.at("max-speed"), "0.5");
}

}  // namespace
}  // namespace haptictwin
