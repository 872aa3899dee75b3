// --sensor-reports applied|reaction: defined once (simulation_options) and taken by
// haptictwin-node and haptictwin-device-sim; an unknown value is refused naming the option.
#include <gtest/gtest.h>

#include <boost/program_options.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "node_app.hpp"
#include "simulation_options.hpp"

namespace haptictwin {
namespace {

// Parses `args` as haptictwin-node does; returns the error ("" if none).
std::string parseNode(std::vector<std::string> args, app::NodeOptions& o) {
  args.insert(args.begin(), "haptictwin-node");
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  std::ostringstream out;
  try {
    app::parseNodeOptions(static_cast<int>(argv.size()), argv.data(), o, out);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(SensorReportsOption, TheNodeTakesItIntoItsSensorParametersAndSettings) {
  app::NodeOptions by_default;
  EXPECT_EQ(parseNode({}, by_default), "");
  EXPECT_EQ(by_default.node.sensor.reports, SensorReports::kApplied);

  app::NodeOptions reaction;
  EXPECT_EQ(parseNode({"--sensor-reports", "reaction"}, reaction), "");
  EXPECT_EQ(reaction.node.sensor.reports, SensorReports::kReaction);
  EXPECT_EQ(reaction.settings["sensor-reports"], "reaction");  // into the sidecar's settings

  app::NodeOptions bad;
  const std::string error = parseNode({"--sensor-reports", "Reaction"}, bad);
  EXPECT_EQ(error.rfind("--sensor-reports: 'Reaction' (known: applied", 0), 0u) << error;
}

TEST(SensorReportsOption, TheDeviceSimsRegistrationParsesTheSameValues) {
  namespace po = boost::program_options;
  for (const auto& [text, expected] :
       {std::pair<const char*, SensorReports>{"applied", SensorReports::kApplied},
        {"reaction", SensorReports::kReaction}}) {
    SensorReports reports =
        expected == SensorReports::kApplied ? SensorReports::kReaction : SensorReports::kApplied;
    po::options_description desc;
    app::addSensorReportsOption(desc, reports);
    const char* argv[] = {"haptictwin-device-sim", "--sensor-reports", text};
    po::variables_map vm;
    po::store(po::parse_command_line(3, argv, desc), vm);
    po::notify(vm);
    EXPECT_EQ(reports, expected) << text;
  }
}

}  // namespace
}  // namespace haptictwin
