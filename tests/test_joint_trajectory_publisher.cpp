// publishJointTrajectory against ros2_trajectory_peer (tests/ros2_peer/trajectory_peer.cpp: plain
// Cyclone DDS, joint_trajectory_controller's QoS), a separate process in this process's own test
// domain on the loopback configuration (CYCLONEDDS_URI from ctest). Every wait is bounded
// (kWait_s); assertions are on what arrived, never on how fast.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "dds_test_domain.hpp"
#include "haptictwin/program/joint_trajectory_yaml.hpp"
#include "haptictwin/ros2/joint_trajectory_publisher.hpp"
#include "haptictwin/ros2/ros2_names.hpp"
#include "trajectory_msgs/msg/dds_/JointTrajectory_.h"

extern char** environ;

namespace haptictwin {
namespace {

// Longest wait for discovery, delivery and the peer's exit (s): far above what loopback needs,
// below ctest's TIMEOUT (60 s) with the three waits of a test together.
constexpr double kWait_s = 15.0;

const char* const kType = trajectory_msgs_msg_dds__JointTrajectory__desc.m_typename;

/// The peer process; killed when a test ends early so that none outlives it.
class Peer {
 public:
  Peer(const std::string& topic, const std::string& output, int domain) {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe2");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
    std::vector<std::string> env = {"ROS_DOMAIN_ID=" + std::to_string(domain)};
    for (char** e = environ; *e != nullptr; ++e) {
      if (std::strncmp(*e, "ROS_DOMAIN_ID=", 14) != 0) env.emplace_back(*e);
    }
    std::vector<char*> envp;
    for (std::string& e : env) envp.push_back(e.data());
    envp.push_back(nullptr);
    const std::string timeout = std::to_string(kWait_s);
    std::vector<std::string> args = {
        HAPTICTWIN_TRAJECTORY_PEER, "--topic", topic, "--output", output, "--timeout", timeout};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int rc = posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&actions);
    ::close(fds[1]);
    stdout_ = fds[0];
    if (rc != 0) {
      pid_ = -1;
      throw std::runtime_error("posix_spawn " + args[0] + ": " + std::strerror(rc));
    }
  }
  ~Peer() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    if (stdout_ >= 0) ::close(stdout_);
  }
  Peer(const Peer&) = delete;
  Peer& operator=(const Peer&) = delete;

  /// Whether the peer printed "ready" (its reader exists) within timeout_s.
  bool waitReady(double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    std::string seen;
    while (seen.find("ready\n") == std::string::npos) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          end - std::chrono::steady_clock::now());
      if (left.count() <= 0) return false;
      pollfd p{stdout_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
      char buffer[256];
      const ssize_t n = ::read(stdout_, buffer, sizeof(buffer));
      if (n <= 0) return false;  // the peer exited
      seen.append(buffer, static_cast<std::size_t>(n));
    }
    return true;
  }

  /// The exit code, or -1 (and the peer killed) after timeout_s.
  int waitExit(double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    for (;;) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      if (std::chrono::steady_clock::now() > end) return -1;  // the destructor kills it
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

 private:
  pid_t pid_ = -1;
  int stdout_ = -1;
};

std::uint64_t bitsOf(double v) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof(bits));
  return bits;
}

// Three joints, four points: doubles that a decimal detour would change (a third, pi, the
// smallest subnormal, -0, the neighbour of 1), times whose nanoseconds are not 0.
JointProgram awkwardProgram() {
  JointProgram p;
  p.joint_names = {"shoulder_pan_joint", "elbow_joint", "wrist_3_joint"};
  p.time_ns = {0, 1'000'000'001, 2'500'000'123, 3'999'999'999};
  p.q = {0.1,
         -1.0 / 3.0,
         M_PI,
         std::numeric_limits<double>::denorm_min(),
         -0.0,
         std::nextafter(1.0, 2.0),
         -123456.789,
         2.0 / 3.0,
         1e-17,
         -M_PI / 7.0,
         std::numeric_limits<double>::epsilon(),
         6.02214076e23};
  p.source_time_s = {0.0, 1.0, 2.5, 4.0};
  p.source_line = {2, 3, 4, 5};
  return p;
}

JointTrajectoryPublishConfig testConfig() {
  JointTrajectoryPublishConfig config;
  config.domain_id = test::acquireTestDomain();
  config.match_timeout_s = kWait_s;
  config.ack_timeout_s = kWait_s;
  return config;
}

// The message of the `Error` publishJointTrajectory throws ("" when it returns); another exception
// type escapes and fails the test.
template <typename Error = std::invalid_argument>
std::string errorOf(const JointProgram& program, const JointTrajectoryPublishConfig& config) {
  try {
    publishJointTrajectory(program, config);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(JointTrajectoryPublisher, TheSubscriberReceivesNamesPositionsAndTimesAsSent) {
  const JointProgram program = awkwardProgram();
  JointTrajectoryPublishConfig config = testConfig();
  config.start_offset_ns = 1'500'000'007;
  const std::string output = std::filesystem::temp_directory_path() /
                             ("haptictwin-" + std::to_string(::getpid()) + "-trajectory.json");
  std::filesystem::remove(output);
  Peer peer(config.topic, output, config.domain_id);
  ASSERT_TRUE(peer.waitReady(kWait_s)) << "the peer never printed ready";

  const JointTrajectoryPublishResult result = publishJointTrajectory(program, config);
  EXPECT_EQ(result.subscribers, 1);
  EXPECT_TRUE(result.acknowledged);
  EXPECT_TRUE(result.reader_reliable);  // the peer's reader is reliable: the ack means it has it
  EXPECT_EQ(result.domain_id, config.domain_id);
  EXPECT_EQ(result.dds_topic, "rt/joint_trajectory_controller/joint_trajectory");
  EXPECT_EQ(result.dds_type, kType);
  ASSERT_EQ(peer.waitExit(kWait_s), 0) << "the peer received nothing";

  std::ifstream in(output);
  const nlohmann::json got = nlohmann::json::parse(in);
  std::filesystem::remove(output);
  EXPECT_EQ(got.at("header").at("stamp").at("sec"), 0);
  EXPECT_EQ(got.at("header").at("stamp").at("nanosec"), 0);
  EXPECT_EQ(got.at("header").at("frame_id"), "");
  EXPECT_EQ(got.at("joint_names").get<std::vector<std::string>>(), program.joint_names);
  const nlohmann::json& points = got.at("points");
  ASSERT_EQ(points.size(), program.numPoints());
  for (std::size_t k = 0; k < program.numPoints(); ++k) {
    const nlohmann::json& point = points[k];
    const std::vector<double> q = point.at("positions").get<std::vector<double>>();
    ASSERT_EQ(q.size(), program.numJoints()) << "point " << k;
    for (std::size_t j = 0; j < q.size(); ++j) {
      EXPECT_EQ(bitsOf(q[j]), bitsOf(program.at(k, j))) << "point " << k << ", joint " << j;
    }
    for (const char* empty : {"velocities", "accelerations", "effort"}) {
      EXPECT_TRUE(point.at(empty).empty()) << "point " << k << " " << empty;
    }
    const std::int64_t t = timeFromStart_ns(program, k, config.start_offset_ns);
    EXPECT_EQ(point.at("time_from_start").at("sec").get<std::int64_t>(), t / 1'000'000'000)
        << "point " << k;
    EXPECT_EQ(point.at("time_from_start").at("nanosec").get<std::int64_t>(), t % 1'000'000'000)
        << "point " << k;
  }
}

TEST(JointTrajectoryPublisher, NoSubscriberThrowsNamingTopicsTypeDomainAndTheFix) {
  JointTrajectoryPublishConfig config = testConfig();
  config.match_timeout_s = 0.2;  // nothing subscribes in this process's own domain
  const std::string why = errorOf<std::runtime_error>(awkwardProgram(), config);
  ASSERT_FALSE(why.empty()) << "published with no subscriber";
  for (const std::string& part :
       {std::string("'") + kDefaultJointTrajectoryTopic + "'",
        "'" + toDdsTopicName(kDefaultJointTrajectoryTopic) + "'", std::string(kType),
        "domain " + std::to_string(config.domain_id), std::string("CYCLONEDDS_URI"),
        std::string("ros2 control list_controllers"), std::string("ROS_DOMAIN_ID")}) {
    EXPECT_NE(why.find(part), std::string::npos) << "'" << part << "' missing from: " << why;
  }
}

TEST(JointTrajectoryPublisher, ABadTopicNameIsRefusedNamingIt) {
  JointTrajectoryPublishConfig config = testConfig();
  config.topic = "joint_trajectory_controller/joint trajectory";
  EXPECT_NE(errorOf(awkwardProgram(), config).find(config.topic), std::string::npos)
      << errorOf(awkwardProgram(), config);
}

TEST(JointTrajectoryPublisher, BadTimeoutsAndDomainsAreRefusedNamingThem) {
  for (const double bad : {0.0, -1.0, std::nan(""), 3600.5}) {
    JointTrajectoryPublishConfig config = testConfig();
    config.match_timeout_s = bad;
    EXPECT_NE(errorOf(awkwardProgram(), config).find("match_timeout_s"), std::string::npos);
    config = testConfig();
    config.ack_timeout_s = bad;
    EXPECT_NE(errorOf(awkwardProgram(), config).find("ack_timeout_s"), std::string::npos);
  }
  JointTrajectoryPublishConfig config = testConfig();
  config.domain_id = 233;
  EXPECT_NE(errorOf(awkwardProgram(), config).find("domain_id 233 is not a DDS domain"),
            std::string::npos);
}

TEST(JointTrajectoryPublisher, ProgramsTheControllerWouldRefuseAreRefusedNamingThePoint) {
  const JointTrajectoryPublishConfig config = testConfig();
  JointProgram empty = awkwardProgram();
  empty.time_ns.clear();
  empty.q.clear();
  EXPECT_NE(errorOf(empty, config).find("0 points"), std::string::npos) << errorOf(empty, config);

  JointProgram repeated = awkwardProgram();
  repeated.time_ns[2] = repeated.time_ns[1];
  EXPECT_NE(errorOf(repeated, config).find("point 2 at 1000000001 ns is not after point 1"),
            std::string::npos)
      << errorOf(repeated, config);

  JointProgram nan = awkwardProgram();
  nan.q[1 * 3 + 2] = std::nan("");
  EXPECT_NE(errorOf(nan, config).find("point 1, joint 'wrist_3_joint'"), std::string::npos)
      << errorOf(nan, config);
}

TEST(JointTrajectoryPublisher, TimesBeyondDurationsInt32SecondsAreRefusedNamingThePoint) {
  // The latest time_from_start: INT32_MAX s + 999999999 ns (the YAML's bound, one source).
  constexpr std::int64_t kLatest_ns = kMaxTimeFromStart_ns;
  static_assert(kLatest_ns == 2147483647LL * 1'000'000'000LL + 999'999'999LL);
  JointTrajectoryPublishConfig config = testConfig();
  JointProgram late = awkwardProgram();
  late.time_ns[3] = kLatest_ns + 1;
  EXPECT_NE(errorOf(late, config).find("point 3 (recording line 5, t = 4 s): time_from_start"),
            std::string::npos)
      << errorOf(late, config);
  // The offset pushes a time that fits alone past the bound (and would overflow int64 unchecked).
  late.time_ns[3] = kLatest_ns;
  config.start_offset_ns = 1;
  EXPECT_NE(errorOf(late, config).find("point 3 (recording line 5, t = 4 s): time_from_start"),
            std::string::npos)
      << errorOf(late, config);
  config.start_offset_ns = -1;
  EXPECT_NE(errorOf(awkwardProgram(), config).find("start time -"), std::string::npos);
}

TEST(JointTrajectoryPublisher, AProgramAboveTheMessageBoundIsRefused) {
  JointProgram big;
  big.joint_names = {"j"};
  big.time_ns.resize(1'000'001);
  for (std::size_t k = 0; k < big.time_ns.size(); ++k)
    big.time_ns[k] = static_cast<std::int64_t>(k);
  big.q.assign(big.time_ns.size(), 0.0);
  const std::string why = errorOf(big, testConfig());
  EXPECT_NE(why.find("1000001 points of 1 joints: at most 1000000 points"), std::string::npos)
      << why;
}

}  // namespace
}  // namespace haptictwin
