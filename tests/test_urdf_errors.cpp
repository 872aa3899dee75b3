// Bad robot descriptions and start configurations: each a clear exception naming the cause.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <sys/stat.h>
#include <unistd.h>

#include "haptictwin/errors.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/model/urdf_loader.hpp"
#include "haptictwin/twin.hpp"
#include "haptictwin/visual/visual_model.hpp"
#include "test_support.hpp"

namespace haptictwin {
namespace {

// Expects loadRobotModel(path) to throw ModelError whose text contains every needle.
void expectModelError(const std::string& path, const ChainSpec& spec,
                      const std::vector<std::string>& needles) {
  try {
    loadRobotModel(path, spec);
    FAIL() << "expected ModelError for " << path;
  } catch (const ModelError& e) {
    const std::string msg = e.what();
    for (const std::string& needle : needles) {
      EXPECT_NE(msg.find(needle), std::string::npos) << "'" << needle << "' not in: " << msg;
    }
  }
}

std::string oneJoint(const std::string& joint_body, const std::string& type = "revolute") {
  return "<robot name=\"r\">\n  <link name=\"a\"/>\n  <link name=\"b\"/>\n"
         "  <joint name=\"j\" type=\"" +
         type + "\">\n    <parent link=\"a\"/><child link=\"b\"/>\n" + joint_body +
         "\n  </joint>\n</robot>\n";
}

// Expects loadRobotModelFromString(xml, "hostile.urdf") to throw ModelError containing every
// needle; returns the message.
std::string expectTextError(const std::string& xml, const std::vector<std::string>& needles,
                            const ChainSpec& spec = {}) {
  try {
    loadRobotModelFromString(xml, "hostile.urdf", spec);
    ADD_FAILURE() << "expected ModelError";
    return "";
  } catch (const ModelError& e) {
    const std::string msg = e.what();
    for (const std::string& needle : needles) {
      EXPECT_NE(msg.find(needle), std::string::npos) << "'" << needle << "' not in: " << msg;
    }
    return msg;
  }
}

const char* kLimit = "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>";

// A joint on one line: name, type, parent, child, and extra elements.
std::string joint(const std::string& name, const std::string& parent, const std::string& child,
                  const std::string& type = "revolute", const std::string& extra = kLimit) {
  return "  <joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent +
         "\"/><child link=\"" + child + "\"/>" + extra + "</joint>\n";
}

// <robot> with links a..e on line 2 and then one joint per line (the first on line 3).
std::string robot(const std::vector<std::string>& joints) {
  std::string xml =
      "<robot name=\"r\">\n  <link name=\"a\"/><link name=\"b\"/>"
      "<link name=\"c\"/><link name=\"d\"/><link name=\"e\"/>\n";
  for (const std::string& j : joints) xml += j;
  return xml + "</robot>\n";
}

TEST(UrdfErrors, TruncatedFileNamesFileAndLine) {
  const std::string full = test::readFile(test::modelPath("panda"));
  const std::string path = test::writeTempFile("truncated.urdf", full.substr(0, full.size() / 2));
  expectModelError(path, {}, {path + ":", "malformed XML"});
}

TEST(UrdfErrors, LowerAboveUpperNamesFileLineJointAndValues) {
  const std::string path = test::writeTempFile(
      "lower_upper.urdf", oneJoint("    <limit lower=\"1.5\" upper=\"-0.5\" effort=\"1\" "
                                   "velocity=\"1\"/>"));
  expectModelError(path, {}, {path + ":4:", "joint 'j'", "1.5", "-0.5", "lower"});
}

TEST(UrdfErrors, RevoluteWithoutLimitsIsAnError) {
  const std::string path =
      test::writeTempFile("no_limits.urdf", oneJoint("    <axis xyz=\"0 0 1\"/>"));
  expectModelError(path, {}, {path + ":4:", "joint 'j'", "<limit"});
}

TEST(UrdfErrors, ZeroAxisOnAMovableJointIsAnError) {
  const std::string path =
      test::writeTempFile("zero_axis.urdf", oneJoint("    <axis xyz=\"0 0 0\"/><limit lower=\"-1\" "
                                                     "upper=\"1\" effort=\"1\" velocity=\"1\"/>"));
  expectModelError(path, {}, {path, "joint 'j'", "axis"});
}

TEST(UrdfErrors, FloatingJointInTheChainIsAnError) {
  const std::string path = test::writeTempFile("floating.urdf", oneJoint("", "floating"));
  expectModelError(path, {}, {path, "joint 'j'", "floating"});
}

TEST(UrdfErrors, MimicJointInTheChainIsRejected) {
  const std::string xml = R"(<robot name="m">
  <link name="a"/><link name="b"/><link name="c"/>
  <joint name="j1" type="revolute"><parent link="a"/><child link="b"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="b"/><child link="c"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j1"/></joint>
</robot>)";
  const std::string path = test::writeTempFile("mimic.urdf", xml);
  expectModelError(path, {}, {path + ":5:", "joint 'j2'", "mimic"});
}

TEST(UrdfErrors, UnknownTipLinkIsNamedWithTheClosestAndTheLeaves) {
  // panda_link8 is a leaf; panda_link0 is the root, no leaf, and not close to the typo.
  expectModelError(test::modelPath("panda"), {"", "panda_lnk8", 1.0},
                   {"panda.urdf: tip link 'panda_lnk8' is not in the URDF: closest 'panda_link8'",
                    "the tree's leaves (tips of chains): ", "'panda_link8'", "links in the URDF"});
  expectModelError(test::modelPath("panda"), {"", "zzz", 1.0},
                   {"tip link 'zzz' is not in the URDF: no link has a similar name"});
}

TEST(UrdfErrors, UnknownBaseLinkIsNamedWithTheClosestAndTheRoot) {
  expectModelError(test::modelPath("panda"), {"panda_link_0", "", 1.0},
                   {"base link 'panda_link_0' is not in the URDF: closest 'panda_link0'",
                    "the tree's root (the usual base): 'panda_link0'"});
}

// A tree of n + 1 links, the smallest text per link: root r and its children x0..x(n-1), each
// a leaf, through fixed joints.
std::string star(int n) {
  std::string xml = "<robot name=\"r\"><link name=\"r\"/>\n";
  for (int i = 0; i < n; ++i) {
    const std::string x = std::to_string(i);
    xml += "<link name=\"x" + x + "\"/><joint name=\"" + x +
           "\" type=\"fixed\"><parent link=\"r\"/><child link=\"x" + x + "\"/></joint>\n";
  }
  return xml + "</robot>\n";
}

// 80,000 links is about the most that kMaxUrdfBytes admits (a larger text is refused unparsed).
TEST(UrdfErrors, AMissingTipInAHugeTreeGivesABoundedMessage) {
  const std::string msg =
      expectTextError(star(80000),
                      {"tip link 'x700000' is not in the URDF: closest 'x70000'",
                       "(80000 in all); 80001 links in the URDF"},
                      {"", "x700000", 1.0});
  EXPECT_LT(msg.size(), 400u) << msg.substr(0, 400);
  // The leaves are listed, not the root (a joint's parent).
  EXPECT_EQ(msg.find("'r'"), std::string::npos) << msg;
}

// Without a tip, the leaves to choose among are listed as after a missing tip: one bound.
TEST(UrdfErrors, TheLeavesToChooseATipAmongHaveTheMissingTipsBound) {
  expectTextError(star(20), {"has 20 leaves; choose the tip link among: 'x0', 'x1', 'x10', "
                             "'x11', 'x12', 'x13', 'x14', 'x15', ... (20 in all)"});
  expectTextError(star(20),
                  {"the tree's leaves (tips of chains): 'x0', 'x1', 'x10', 'x11', "
                   "'x12', 'x13', 'x14', 'x15', ... (20 in all)"},
                  {"", "y", 1.0});
}

TEST(UrdfErrors, TheLeavesOfPr2AreListedForAMissingTip) {
  const std::string pr2 = test::sharedDir();
  if (pr2.empty()) GTEST_SKIP() << "../shared is not present";
  expectModelError(pr2 + "/urdf-corpus/pr2.urdf", {"", "r_gripper", 1.0},
                   {"tip link 'r_gripper' is not in the URDF: closest 'r_gripper_",
                    "the tree's leaves (tips of chains): 'r_gripper_", "82 links in the URDF"});
}

TEST(UrdfErrors, TipNotBelowBaseIsAnError) {
  expectModelError(test::modelPath("panda"), {"panda_link5", "panda_link2", 1.0},
                   {"'panda_link2'", "not below", "'panda_link5'"});
}

TEST(UrdfErrors, MissingAndEmptyFiles) {
  expectModelError("/nonexistent/robot.urdf", {},
                   {"/nonexistent/robot.urdf: no such file (expected a URDF file)"});
  expectModelError(test::writeTempFile("empty.urdf", "  \n"), {}, {"empty.urdf", "empty"});
}

TEST(UrdfErrors, NotARobotAndBadScale) {
  expectModelError(test::writeTempFile("html.urdf", "<html></html>"), {}, {"not a URDF"});
  expectModelError(test::modelPath("panda"), {"", "", -1.0}, {"scale", "-1"});
}

TEST(UrdfErrors, CorpusErrorRowIsRejectedWithAClearMessage) {
  const std::string shared = test::sharedDir();
  if (shared.empty()) GTEST_SKIP() << "../shared is not present";
  const std::string path = shared + "/urdf-corpus/spot_arm_fragment.urdf";
  expectModelError(path, {"base_arm_link", "finger", 1.0}, {path, "invalid URDF"});
}

// ---- Kinematic cycles (urdfdom takes a link with two parents silently; a cycle made the leaf
// search recurse without end and the tip -> base walk loop growing memory).

TEST(UrdfErrors, LinkWithTwoParentJointsIsRefusedNamingBoth) {
  // urdfdom keeps the last parent joint silently and the robot loaded.
  expectTextError(
      robot({joint("j1", "a", "b"), joint("j2", "b", "c"), joint("j3", "a", "c"),
             joint("j4", "c", "d"), joint("j5", "d", "e")}),
      {"hostile.urdf:5:", "link 'c'", "two parent joints", "'j2' (line 4)", "'j3' (line 5)"});
}

TEST(UrdfErrors, SelfLoopJointIsRefused) {
  // The loop makes b its own child: the recursive leaf search overflowed the stack.
  expectTextError(robot({joint("j1", "a", "b"), joint("loop", "b", "b"), joint("j2", "b", "c"),
                         joint("j3", "c", "d"), joint("j4", "d", "e")}),
                  {"hostile.urdf:4:", "joint 'loop'", "link 'b'", "cycle"});
}

TEST(UrdfErrors, TipInsideADisconnectedCycleIsRefused) {
  // a -> b is the tree; c -> d -> e -> c is a cycle beside it, and the tip is in it.
  expectTextError(robot({joint("j1", "a", "b"), joint("jc", "c", "d"), joint("jd", "d", "e"),
                         joint("je", "e", "c")}),
                  {"hostile.urdf:4:", "'jc'", "'jd'", "'je'", "cycle"}, {"a", "e", 1.0});
}

// A serial chain l0 -> l1 -> ... -> l<n> whose first joint is revolute and the others fixed.
std::string serialChain(int n) {
  std::string xml = "<robot name=\"long\"><link name=\"l0\"/>\n";
  for (int i = 1; i <= n; ++i) {
    const std::string p = "l" + std::to_string(i - 1), c = "l" + std::to_string(i);
    xml +=
        "<link name=\"" + c + "\"/>" +
        joint("j" + std::to_string(i), p, c, i == 1 ? "revolute" : "fixed", i == 1 ? kLimit : "");
  }
  return xml + "</robot>\n";
}

TEST(UrdfErrors, TreeDepthIsBounded) {
  // urdfdom recurses once per joint (a 150,000-link chain overflowed its stack); the loader's
  // leaf search and tip -> base walk are loops.
  const RobotModel m = loadRobotModelFromString(serialChain(1000), "long.urdf");
  EXPECT_EQ(m.getTipLink(), "l1000");
  EXPECT_EQ(m.getNumJoints(), 1);
  expectTextError(serialChain(1001),
                  {"hostile.urdf:1002:", "link 'l1001'", "more than 1000 joints below its root"});
}

// ---- Size, depth and attributes, bounded before tinyxml (which recurses per level and checks
// attributes pairwise) or urdfdom see the text.

TEST(UrdfErrors, DeepNestingIsRefusedBeforeTheXmlParser) {
  const int depth = 100000;
  std::string xml = "<robot name=\"r\">\n";
  for (int i = 0; i < depth; ++i) xml += "<a>";
  for (int i = 0; i < depth; ++i) xml += "</a>";
  xml += "\n</robot>\n";
  expectTextError(xml, {"hostile.urdf:2:", "nested deeper than 100 levels"});
  // The visual model parses the same text through the same guard.
  const RobotModel model = loadRobotModel(test::modelPath("scara"));
  EXPECT_THROW(loadVisualModel(model, xml, VisualOptions{}), ModelError);
}

TEST(UrdfErrors, TooManyAttributesOnOneElementAreRefused) {
  std::string xml = "<robot name=\"r\">\n  <link name=\"a\"\n";
  for (int i = 0; i < 200000; ++i) xml += " x" + std::to_string(i) + "=\"1\"";
  xml += "/>\n</robot>\n";
  expectTextError(xml, {"hostile.urdf:3:", "<link>", "more than 64 attributes"});
}

TEST(UrdfErrors, TextLargerThanTheSizeBoundIsRefused) {
  std::string xml = "<robot name=\"r\">\n<!--";
  xml.append((size_t{8} << 20), ' ');
  xml += "-->\n</robot>\n";
  expectTextError(xml, {"hostile.urdf", "larger than the limit of 8388608 bytes (8 MiB)"});
}

// ---- Magnitudes: finite but huge values gave NaN q, qd and poses from the first step.

TEST(UrdfErrors, HugeOriginIsRefusedNamingLineJointValueAndBound) {
  expectTextError(oneJoint("    <origin xyz=\"1e300 0 0\"/>" + std::string(kLimit)),
                  {"hostile.urdf:4:", "joint 'j'", "1e+300", "1000 m"});
  // 10 m is fine, but not at scale 1000.
  const std::string ten = oneJoint("    <origin xyz=\"10 0 0\"/>" + std::string(kLimit));
  EXPECT_NO_THROW(loadRobotModelFromString(ten, "ten.urdf"));
  expectTextError(ten, {"hostile.urdf:4:", "joint 'j'", "10000", "scale 1000", "1000 m"},
                  {"", "", 1000.0});
}

TEST(UrdfErrors, ScaleOutsideItsRangeIsRefused) {
  const std::string xml = oneJoint(kLimit);
  for (const double scale : {1e300, 1e-300, 1e4, 1e-4}) {
    SCOPED_TRACE(scale);
    expectTextError(xml, {"hostile.urdf", "scale", "[0.001, 1000]"}, {"", "", scale});
  }
  EXPECT_NO_THROW(loadRobotModelFromString(xml, "ok.urdf", {"", "", 1e3}));
  EXPECT_NO_THROW(loadRobotModelFromString(xml, "ok.urdf", {"", "", 1e-3}));
}

TEST(UrdfErrors, HugeLimitsAndAxesAreRefused) {
  expectTextError(
      oneJoint("<limit lower=\"-1e300\" upper=\"1\" effort=\"1\" velocity=\"1\"/>", "prismatic"),
      {"hostile.urdf:4:", "joint 'j'", "lower limit", "-1e+300", "1000 m"});
  expectTextError(oneJoint("<limit lower=\"-1\" upper=\"1e300\" effort=\"1\" velocity=\"1\"/>"),
                  {"hostile.urdf:4:", "joint 'j'", "1e+300", "1000 rad"});
  expectTextError(oneJoint("<axis xyz=\"1e300 0 0\"/>" + std::string(kLimit)),
                  {"hostile.urdf:4:", "joint 'j'", "axis", "1e+300"});
  // A chain whose lengths are each within the bound but add up beyond it.
  std::vector<std::string> joints;
  for (const auto& [p, c] : {std::pair{"a", "b"}, {"b", "c"}, {"c", "d"}}) {
    joints.push_back(joint(std::string("j") + p, p, c, "revolute",
                           "<origin xyz=\"0 0 400\"/>" + std::string(kLimit)));
  }
  joints.push_back(joint("jd", "d", "e", "fixed", ""));
  expectTextError(robot(joints), {"hostile.urdf", "reach", "1200", "1000 m"});
}

// ---- Limits that urdfdom reads as 0 when missing: the robot loaded locked, exit 0.

TEST(UrdfErrors, LimitWithoutLowerOrUpperIsRefused) {
  expectTextError(oneJoint("<limit effort=\"1\" velocity=\"1\"/>"),
                  {"hostile.urdf:4:", "joint 'j'", "lower and upper", "continuous or fixed"});
  expectTextError(oneJoint("<limit upper=\"0.3\" effort=\"1\" velocity=\"1\"/>", "prismatic"),
                  {"hostile.urdf:4:", "joint 'j'", "lower and upper", "fixed"});
}

TEST(UrdfErrors, EmptyRangeIsRefused) {
  expectTextError(oneJoint("<limit lower=\"0.5\" upper=\"0.5\" effort=\"1\" velocity=\"1\"/>"),
                  {"hostile.urdf:4:", "joint 'j'", "empty range", "0.5", "lower < upper"});
}

// ---- Messages.

TEST(UrdfErrors, TruncatedFileNamesItsRealLastLine) {
  const std::string full = test::readFile(test::modelPath("panda"));
  for (const size_t cut : {full.size() / 2, full.find("<joint") + 10, full.size() - 3}) {
    const std::string text = full.substr(0, cut);
    const size_t newlines = static_cast<size_t>(std::count(text.begin(), text.end(), '\n'));
    const std::string last = std::to_string(newlines + (text.back() == '\n' ? 0 : 1));
    SCOPED_TRACE(cut);
    expectTextError(text, {"hostile.urdf:" + last + ":", "unexpected end of file at line " + last});
  }
}

TEST(UrdfErrors, MismatchedEndTagIsNotCalledAnEndOfFile) {
  const std::string msg =
      expectTextError("<robot name='x'>\n<link name='a'>\n</robot>\n", {"malformed XML"});
  EXPECT_EQ(msg.find("end of file"), std::string::npos) << msg;
}

TEST(UrdfErrors, LongNamesAreShortenedInMessages) {
  const std::string name(1000000, 'n');
  const std::string msg =
      expectTextError(oneJoint("<limit lower=\"1\" upper=\"0\" effort=\"1\" velocity=\"1\"/>")
                          .replace(oneJoint("").find("name=\"j\"") + 6, 1, name),
                      {"hostile.urdf:4:", "(1000000 bytes)", "lower limit"});
  EXPECT_LT(msg.size(), 400u) << msg.substr(0, 400);
  const std::string tip = expectTextError(oneJoint(kLimit), {"(1000000 bytes)"}, {"", name, 1.0});
  EXPECT_LT(tip.size(), 400u) << tip.substr(0, 400);
  // urdfdom's own messages (here: a duplicate link name) are cut too.
  const std::string dup = expectTextError(
      "<robot name=\"r\"><link name=\"" + name + "\"/><link name=\"" + name + "\"/></robot>",
      {"invalid URDF", "(", "bytes)"});
  EXPECT_LT(dup.size(), 600u) << dup.substr(0, 600);
}

TEST(UrdfErrors, BinaryBytesAreEscapedInMessages) {
  const std::string name = "j\x01\x1b[2J\xff";
  const std::string msg =
      expectTextError(oneJoint("<limit lower=\"1\" upper=\"0\" effort=\"1\" velocity=\"1\"/>")
                          .replace(oneJoint("").find("name=\"j\"") + 6, 1, name),
                      {"joint 'j\\x01\\x1b[2J\\xff'"});
  EXPECT_TRUE(std::all_of(msg.begin(), msg.end(), [](char c) {
    return static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) < 0x7f;
  })) << msg;
  // A quote in a name is escaped, so that the quoted name ends where the name does.
  expectTextError(oneJoint("<limit lower=\"1\" upper=\"0\" effort=\"1\" velocity=\"1\"/>")
                      .replace(oneJoint("").find("name=\"j\"") + 6, 1, "j'"),
                  {"joint 'j\\''"});
  expectTextError(std::string("<robot name=\"r\">\n\n<link name=\"a\0\"/></robot>", 38),
                  {"hostile.urdf:3:", "not a text file", "NUL"});
}

// A path is input too: the pre-scan's, the size bound's and the tree checks' messages name it
// escaped (they echoed it raw, so a path with ESC and a newline reached the terminal).
TEST(UrdfErrors, ABinaryPathIsEscapedInTheLoadersMessages) {
  const std::string dir =
      std::filesystem::path(test::writeTempFile("binary_path_dir.urdf", "")).parent_path();
  const std::string path = dir + "/r\x1b[2J\nx.urdf";
  const std::string shown = "'" + dir + "/r\\x1b[2J\\nx.urdf'";
  const auto printable = [](const std::string& msg) {
    return std::all_of(msg.begin(), msg.end(), [](char c) {
      return static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) < 0x7f;
    });
  };
  { std::ofstream(path, std::ios::binary) << std::string("<robot name=\"r\">\0</robot>\n", 24); }
  try {
    loadRobotModel(path);
    ADD_FAILURE() << "a NUL byte was loaded";
  } catch (const ModelError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(shown + ":1: ", 0), 0u) << e.what();
    EXPECT_TRUE(printable(e.what())) << e.what();
  }
  {
    std::ofstream out(path, std::ios::binary);
    out << "<robot name=\"r\">\n<!--" << std::string(std::size_t{8} << 20, ' ')
        << "-->\n</robot>\n";
  }
  try {
    loadRobotModel(path);
    ADD_FAILURE() << "a file above the size bound was loaded";
  } catch (const ModelError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(shown + ": the URDF file", 0), 0u) << e.what();
    EXPECT_TRUE(printable(e.what())) << e.what();
  }
  std::filesystem::remove(path);
  try {  // the tree and limit checks name the source given to loadRobotModelFromString
    loadRobotModelFromString(oneJoint("<limit lower=\"1\" upper=\"0\"/>"), path);
    ADD_FAILURE() << "an empty range was loaded";
  } catch (const ModelError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(shown + ":", 0), 0u) << e.what();
    EXPECT_TRUE(printable(e.what())) << e.what();
  }
}

TEST(UrdfErrors, DirectoryAndUnreadablePathsSayWhy) {
  const std::string dir =
      std::filesystem::path(test::writeTempFile("in_dir.urdf", "")).parent_path();
  expectModelError(dir, {}, {dir + ": is a directory, not a file (expected a URDF file)"});
  const std::string file = test::writeTempFile("not_a_dir.urdf", "x");
  expectModelError(file + "/robot.urdf", {}, {"cannot open it: Not a directory"});
}

// Before: a FIFO blocked the loader until something wrote to it, a dangling link read as a
// missing file.
TEST(UrdfErrors, AFifoAndADanglingLinkAreNamed) {
  const std::string dir =
      std::filesystem::path(test::writeTempFile("in_dir.urdf", "")).parent_path();
  const std::string fifo = dir + "/robot_fifo.urdf", link = dir + "/robot_link.urdf";
  std::filesystem::remove(fifo);
  std::filesystem::remove(link);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::filesystem::create_symlink(dir + "/gone.urdf", link);
  expectModelError(fifo, {}, {fifo + ": is a FIFO (named pipe), not a regular file"});
  expectModelError(
      link, {},
      {link + ": is a symbolic link to '" + dir + "/gone.urdf" + "', which does not exist"});
  std::filesystem::remove(fifo);
  std::filesystem::remove(link);
}

// Root reads any file: this runs only as another user (setpriv --reuid nobody ...).
TEST(UrdfErrors, AnUnreadableFileSaysPermissionDenied) {
  if (::geteuid() == 0) GTEST_SKIP() << "root is not denied; run as another user";
  const std::string path = test::writeTempFile("unreadable.urdf", "<robot/>");
  std::filesystem::permissions(path, std::filesystem::perms::none);
  expectModelError(path, {}, {path + ": cannot open it: Permission denied (expected a URDF file)"});
  std::filesystem::remove(path);
}

TEST(StartConfiguration, OutsideLimitsIsAnErrorNamingJointAndValue) {
  auto model = std::make_shared<const RobotModel>(loadRobotModel(test::modelPath("panda")));
  Eigen::VectorXd q = model->getDefaultConfiguration();
  q[3] = 0.5;  // panda_joint4 range is [-3.0718, -0.0698]
  try {
    Twin twin(model, TwinParameters{}, TwinPlacement{}, q);
    FAIL() << "expected ConfigurationError";
  } catch (const OutOfLimitsError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("panda_joint4"), std::string::npos) << msg;
    EXPECT_NE(msg.find("0.5"), std::string::npos) << msg;
    EXPECT_NE(msg.find("-0.0698"), std::string::npos) << msg;
    // The library names its own fix, no app's option; problem() is the message without it.
    EXPECT_EQ(msg, e.problem() +
                       ": give a position inside the limits, or clamp it onto the nearest limit "
                       "(OutOfLimits::kClamp)");
    EXPECT_EQ(e.problem().find("clamp"), std::string::npos) << e.problem();
  }
}

TEST(StartConfiguration, ClampingOnRequestStartsAtTheLimitAtRest) {
  auto model = std::make_shared<const RobotModel>(loadRobotModel(test::modelPath("panda")));
  Eigen::VectorXd q = model->getDefaultConfiguration();
  q[3] = 0.5;
  Twin twin(model, TwinParameters{}, TwinPlacement{}, q, OutOfLimits::kClamp);
  EXPECT_DOUBLE_EQ(twin.getQ()[3], model->getJoint(3).upper);
  EXPECT_EQ(twin.getLimitStates()[3], LimitState::kAtUpper);
  EXPECT_EQ(twin.getQd().norm(), 0.0);
  // No jump: the first step with zero wrench keeps the setpoint where it started.
  const Eigen::Isometry3d start = twin.getX_HF_setpoint();
  twin.step(1e-3, Vector6d::Zero());
  EXPECT_LT((twin.getX_HF_setpoint().translation() - start.translation()).norm(), 1e-12);
}

TEST(StartConfiguration, WrongSizeAndNaNAreErrors) {
  auto model = std::make_shared<const RobotModel>(loadRobotModel(test::modelPath("scara")));
  EXPECT_THROW(Twin(model, TwinParameters{}, TwinPlacement{}, Eigen::VectorXd::Zero(3)),
               ConfigurationError);
  Eigen::VectorXd q = model->getDefaultConfiguration();
  q[1] = std::nan("");
  EXPECT_THROW(Twin(model, TwinParameters{}, TwinPlacement{}, q), ConfigurationError);
}

}  // namespace
}  // namespace haptictwin
