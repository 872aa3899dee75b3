// haptictwin-node against the reference device process haptictwin-device-sim, both real
// processes talking UDP on loopback: a 10 s closed loop replayed bit-exactly in batch, a faulty
// link, the watchdog, SIGTERM mid-run, and a device that never answers.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>
#include <thread>
#include <utility>

#include "haptictwin/node/udp_socket.hpp"

namespace haptictwin {
namespace {

namespace fs = std::filesystem;

/// A child process; killed when the test ends early (a failed ASSERT) so that none outlives it.
struct Process {
  pid_t pid = -1;
  Process() = default;
  Process(Process&& other) noexcept : pid(std::exchange(other.pid, -1)) {}
  Process& operator=(Process&&) = delete;
  ~Process() {
    if (pid > 0) {
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
    }
  }
};

Process spawn(const std::vector<std::string>& args, const std::string& log) {
  Process p;
  p.pid = fork();
  if (p.pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return p;
}

/// Exit code, or -1 (and the process killed) after timeout_s.
int waitExit(Process& p, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    int status = 0;
    if (waitpid(p.pid, &status, WNOHANG) == p.pid) {
      p.pid = -1;
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    if (std::chrono::steady_clock::now() > end) {
      kill(p.pid, SIGKILL);
      waitpid(p.pid, &status, 0);
      p.pid = -1;
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The number after "key": in a JSON text (the first occurrence); NaN when absent.
double jsonNumber(const std::string& json, const std::string& key) {
  std::smatch m;
  if (!std::regex_search(json, m, std::regex("\"" + key + "\": (-?[0-9.eE+-]+)"))) return NAN;
  return std::stod(m[1]);
}

/// The number after "key": inside the JSON object named `object` (flat objects only).
double jsonNumberIn(const std::string& json, const std::string& object, const std::string& key) {
  std::smatch m;
  if (!std::regex_search(
          json, m, std::regex("\"" + object + "\": \\{[^}]*\"" + key + "\": (-?[0-9.eE+-]+)"))) {
    return NAN;
  }
  return std::stod(m[1]);
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return static_cast<int>(i);
    }
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
  double at(std::size_t row, const std::string& name) const {
    return std::stod(rows[row][static_cast<std::size_t>(col(name))]);
  }
};

Csv readCsv(const std::string& path) {
  Csv csv;
  std::ifstream in(path);
  std::string line;
  auto split = [](const std::string& l) {
    std::vector<std::string> out;
    std::stringstream s(l);
    for (std::string f; std::getline(s, f, ',');) out.push_back(f);
    return out;
  };
  if (std::getline(in, line)) csv.header = split(line);
  while (std::getline(in, line)) csv.rows.push_back(split(line));
  return csv;
}

/// Polls `done` every 20 ms until it holds (true) or timeout_s passes (false). The timeout only
/// bounds a hang; nothing is timed by it.
template <class Condition>
bool waitFor(const Condition& done, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

/// Lines in a file that another process appends to (0 when it does not exist).
std::size_t countLines(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::size_t n = 0;
  char buf[65536];
  while (in.read(buf, sizeof(buf)) || in.gcount() > 0) {
    n += static_cast<std::size_t>(std::count(buf, buf + in.gcount(), '\n'));
  }
  return n;
}

// Tests that are not about the watchdogs (the node's --watchdog, the device's
// --setpoint-timeout) set them to this (s): no stall of a busy machine trips them, a dead peer
// still ends the session. A stall of a few tens of ms is normal on this shared VM (docs/node.md).
constexpr const char* kHangTimeout = "5";
/// The node's cycle (s): --rate 1000, the default.
constexpr double kPeriod = 1e-3;

/// What the node measured about its own timing (the JSON's "timing" object), in s.
struct NodeTiming {
  double wake_latency_max = NAN;  ///< the latest any cycle woke after its deadline
  double work_max = NAN;          ///< the longest cycle, from wake-up to the command sent
  double cycle_gap_max = NAN;     ///< the longest time between two consecutive wake-ups
  double skipped = NAN;           ///< cycles the clock dropped (re-anchoring after a stall)
};

NodeTiming readTiming(const std::string& json) {
  NodeTiming t;
  t.wake_latency_max = jsonNumberIn(json, "wake_latency", "max_us") * 1e-6;
  t.work_max = jsonNumberIn(json, "work", "max_us") * 1e-6;
  t.cycle_gap_max = kPeriod + jsonNumberIn(json, "period_jitter", "max_us") * 1e-6;
  t.skipped = jsonNumber(json, "skipped_cycles");
  return t;
}

/// UDP datagrams the kernel dropped because a receive buffer was full, counted machine-wide
/// (RcvbufErrors in /proc/net/snmp); NaN when unreadable.
double readUdpReceiveBufferErrors() {
  std::ifstream in("/proc/net/snmp");
  std::string names, values;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("Udp: ", 0) != 0) continue;
    if (names.empty()) {
      names = line;
    } else {
      values = line;
      break;
    }
  }
  std::istringstream n(names), v(values);
  for (std::string name, value; n >> name && v >> value;) {
    if (name == "RcvbufErrors") return std::stod(value);
  }
  return NAN;
}

std::uint16_t freePort() {
  return UdpSocket::bind("127.0.0.1", 0).getLocalPort();
}

class NodeLoopback : public ::testing::Test {
 protected:
  void SetUp() override {
    // Per process too: other checkouts on this machine run the same tests at the same time.
    dir_ = fs::temp_directory_path() /
           ("haptictwin_loopback_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    port_ = std::to_string(freePort());
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);  // kept for a look when the test failed
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  Process startDevice(std::vector<std::string> extra) {
    std::vector<std::string> args = {HAPTICTWIN_DEVICE_SIM, "--listen", "127.0.0.1:" + port_,
                                     "--duration", "60"};
    args.insert(args.end(), extra.begin(), extra.end());
    return spawn(args, path("device.log"));
  }
  Process startNode(std::vector<std::string> extra) {
    std::vector<std::string> args = {HAPTICTWIN_NODE, "--device", "udp:127.0.0.1:" + port_,
                                     "--output", path("run.csv")};
    args.insert(args.end(), extra.begin(), extra.end());
    return spawn(args, path("node.log"));
  }
  std::string nodeLog() const { return readText(path("node.log")); }

  fs::path dir_;
  std::string port_;
};

TEST_F(NodeLoopback, TenSecondClosedLoopReplaysBitExactlyInBatch) {
  // Bit-exact replay needs a session without freezes (a freeze zeroes the twin's velocity).
  Process device = startDevice({"--exit-on-stop", "--setpoint-timeout", kHangTimeout});
  Process node = startNode({"--duration", "10", "--watchdog", kHangTimeout});
  ASSERT_EQ(waitExit(node, 60), 0) << nodeLog();
  EXPECT_EQ(waitExit(device, 10), 0) << readText(path("device.log"));
  const std::string json = readText(path("run.json"));
  const Csv csv = readCsv(path("run.csv"));
  const double steps = jsonNumber(json, "rendering_cycles");
  EXPECT_EQ(steps, 10000);  // --duration counts twin time
  ASSERT_EQ(static_cast<double>(csv.rows.size()), steps + 1) << "initial row + one per step";
  EXPECT_EQ(jsonNumber(json, "rows_written"), steps);
  EXPECT_EQ(jsonNumber(json, "freezes"), 0);
  EXPECT_EQ(jsonNumber(json, "records_dropped"), 0);

  // The ramp brought the robot to the twin's flange pose before the first step.
  const double dx = csv.at(1, "p_HF_actual_x") - csv.at(0, "p_HF_setpoint_x");
  const double dy = csv.at(1, "p_HF_actual_y") - csv.at(0, "p_HF_setpoint_y");
  const double dz = csv.at(1, "p_HF_actual_z") - csv.at(0, "p_HF_setpoint_z");
  EXPECT_LT(std::sqrt(dx * dx + dy * dy + dz * dz), 0.002 + 1e-3);
  // The hand moved the twin 10 cm along x then y: E followed (and the robot followed E).
  double max_travel = 0.0, max_tracking = 0.0;
  for (std::size_t r = 1; r < csv.rows.size(); ++r) {
    const double ex = csv.at(r, "p_RE_x") - csv.at(0, "p_RE_x");
    const double ey = csv.at(r, "p_RE_y") - csv.at(0, "p_RE_y");
    max_travel = std::max(max_travel, std::hypot(ex, ey));
    max_tracking =
        std::max(max_tracking, std::hypot(csv.at(r, "p_HF_sent_x") - csv.at(r, "p_HF_actual_x"),
                                          csv.at(r, "p_HF_sent_y") - csv.at(r, "p_HF_actual_y")));
  }
  EXPECT_GT(max_travel, 0.08);
  EXPECT_LT(max_tracking, 0.02);

  // Replay the recorded wrench log in batch: the same joint trajectory, bit for bit.
  Process batch = spawn({HAPTICTWIN_BATCH, "--input", path("run.wrench.csv"), "--output",
                         path("replay.csv"), "--model", "panda", "--dt", "0.001"},
                        path("batch.log"));
  ASSERT_EQ(waitExit(batch, 120), 0) << readText(path("batch.log"));
  const Csv replay = readCsv(path("replay.csv"));
  ASSERT_EQ(replay.rows.size(), csv.rows.size());
  for (const char* joint : {"q_panda_joint1", "q_panda_joint4", "q_panda_joint7"}) {
    const int a = csv.col(joint), b = replay.col(joint);
    std::size_t differing = 0;
    for (std::size_t r = 0; r < csv.rows.size(); ++r) {
      differing +=
          csv.rows[r][static_cast<std::size_t>(a)] != replay.rows[r][static_cast<std::size_t>(b)];
    }
    EXPECT_EQ(differing, 0u) << joint;
  }
}

TEST_F(NodeLoopback, FaultyLinkIsRejectedAndCountedAndTheRateIsKept) {
  Process device = startDevice({"--exit-on-stop", "--loss", "0.1", "--reorder", "0.05",
                                "--duplicate", "0.05", "--malformed", "0.05"});
  const double kernel_drops_before = readUdpReceiveBufferErrors();
  Process node = startNode({"--duration", "5"});
  ASSERT_EQ(waitExit(node, 60), 0) << nodeLog();
  EXPECT_EQ(waitExit(device, 10), 0);
  const double kernel_drops = readUdpReceiveBufferErrors() - kernel_drops_before;
  const std::string json = readText(path("run.json"));
  // Every datagram the device sent was received and classified once: accepted, malformed,
  // duplicate, stale or foreign. The device sends a sample (unless lost), maybe its duplicate,
  // and a held-back (reordered) one after the next; one may still be held at exit.
  std::smatch m;
  const std::string device_log = readText(path("device.log"));
  ASSERT_TRUE(std::regex_search(device_log, m,
                                std::regex("([0-9]+) samples sent \\([0-9]+ dropped, ([0-9]+) "
                                           "duplicated, ([0-9]+) reordered")))
      << device_log;
  const double sent = std::stod(m[1]) + std::stod(m[2]) + std::stod(m[3]);
  double classified = 0.0;
  for (const char* key : {"received", "rejected", "duplicates", "stale", "foreign"}) {
    classified += jsonNumberIn(json, "link", key);
  }
  std::cout << "[ measured ] the device sent " << sent << " datagrams, the node classified "
            << classified << "; " << kernel_drops << " kernel drops on the machine\n";
  EXPECT_LE(classified, sent);
  // Short only by what the kernel dropped (counted machine-wide, so other tests' drops are
  // allowed too), the one still held, and what the device sent in its last two cycles (3
  // datagrams at most each), which may arrive after the node's last poll.
  EXPECT_GE(classified, sent - kernel_drops - 1 - 2 * 3) << kernel_drops << " kernel drops";
  EXPECT_GT(jsonNumberIn(json, "link", "rejected"), 100);  // malformed: size, version, NaN, magic
  EXPECT_GT(jsonNumberIn(json, "link", "duplicates"), 100);
  EXPECT_GT(jsonNumberIn(json, "link", "stale"), 50);  // reordered: arrived after a newer one
  EXPECT_GT(jsonNumberIn(json, "link", "lost"), 300);
  EXPECT_EQ(jsonNumber(json, "rendering_cycles"), 5000);
  // The loop kept its rate. Each row is a cycle that stepped the twin once; every other cycle
  // between the first row and the last was frozen.
  const Csv csv = readCsv(path("run.csv"));
  ASSERT_EQ(csv.rows.size(), 5001u);
  const std::size_t last = csv.rows.size() - 1;
  const double cycles = csv.at(last, "cycle") - csv.at(1, "cycle");
  EXPECT_EQ(cycles, static_cast<double>(last - 1) + jsonNumber(json, "frozen_cycles"));
  EXPECT_NEAR(csv.at(last, "time_s") - csv.at(1, "time_s"), static_cast<double>(last - 1) * kPeriod,
              1e-9);
  // Each cycle wakes at its deadline plus a wake latency, and consecutive cycles have
  // consecutive deadlines, one period apart, except where the clock dropped cycles after a
  // stall. So the wall time between the two rows is `cycles` periods, plus at most the dropped
  // ones, give or take the largest latency the node measured (1 ns: the clock's resolution).
  const NodeTiming t = readTiming(json);
  const double wall = csv.at(last, "wall_time_s") - csv.at(1, "wall_time_s");
  std::cout << "[ measured ] " << cycles << " cycles, " << t.skipped
            << " skipped, wake latency max " << t.wake_latency_max << " s; wall " << wall << " s\n";
  EXPECT_GE(wall, cycles * kPeriod - t.wake_latency_max - 1e-9);
  EXPECT_LE(wall, (cycles + t.skipped) * kPeriod + t.wake_latency_max + 1e-9)
      << t.skipped << " cycles skipped";
}

TEST_F(NodeLoopback, WatchdogFreezesTheTwinAndFreshDataResumesIt) {
  constexpr double kOutageAt = 1.5, kWatchdogTimeout = 0.04;
  Process device = startDevice({"--exit-on-stop", "--outage-at", std::to_string(kOutageAt),
                                "--outage-for", "0.2", "--setpoint-timeout", kHangTimeout});
  Process node = startNode({"--duration", "3", "--watchdog", std::to_string(kWatchdogTimeout)});
  ASSERT_EQ(waitExit(node, 60), 0) << nodeLog();
  EXPECT_EQ(waitExit(device, 10), 0);
  const std::string json = readText(path("run.json"));
  // The outage trips the watchdog; so may a stall of the device longer than 40 ms on a busy
  // machine. Every freeze is the watchdog's.
  const double trips = jsonNumber(json, "watchdog_trips");
  EXPECT_GE(trips, 1);
  EXPECT_EQ(jsonNumber(json, "freezes"), trips);
  EXPECT_NE(json.find("\"replay_exact\": false"), std::string::npos);
  // In the recording the twin advanced one step per row, also across a freeze; the frozen
  // cycles are the gaps in the cycle count, one gap per freeze. The outage's gap is the one
  // nearest to its twin time.
  const Csv csv = readCsv(path("run.csv"));
  double frozen = 0.0, nearest = INFINITY;
  std::size_t gaps = 0, resumed = 0;
  for (std::size_t r = 2; r < csv.rows.size(); ++r) {
    ASSERT_NEAR(csv.at(r, "time_s") - csv.at(r - 1, "time_s"), kPeriod, 1e-9) << "row " << r;
    const double unrecorded = csv.at(r, "cycle") - csv.at(r - 1, "cycle") - 1.0;
    if (unrecorded == 0.0) continue;
    ++gaps;
    frozen += unrecorded;
    if (std::abs(csv.at(r, "time_s") - kOutageAt) < nearest) {
      nearest = std::abs(csv.at(r, "time_s") - kOutageAt);
      resumed = r;
    }
  }
  EXPECT_EQ(frozen, jsonNumber(json, "frozen_cycles"));
  EXPECT_EQ(static_cast<double>(gaps), trips);
  ASSERT_GT(resumed, 0u);

  // The outage's freeze lasts the outage, as the device measured it between the samples around
  // it, less the watchdog's 40 ms. The node's own timing adds the rest: it sees a sample up to
  // one cycle gap after it is sent (and may stamp it up to one cycle's work before), and it
  // trips the watchdog at the first cycle after the timeout (up to one cycle gap late).
  std::smatch m;
  const std::string device_log = readText(path("device.log"));
  ASSERT_TRUE(std::regex_search(device_log, m,
                                std::regex("outage were sent ([0-9.e+-]+) to ([0-9.e+-]+) s")))
      << device_log;
  const double outage_min = std::stod(m[1]), outage_max = std::stod(m[2]);
  const NodeTiming t = readTiming(json);
  const double span = csv.at(resumed, "wall_time_s") - csv.at(resumed - 1, "wall_time_s");
  std::cout << "[ measured ] " << trips << " watchdog trips; the outage's freeze " << span
            << " s, the device's gap " << outage_min << " s, node cycle gap max " << t.cycle_gap_max
            << " s, work max " << t.work_max << " s\n";
  EXPECT_GE(span, outage_min - kWatchdogTimeout - t.cycle_gap_max - t.work_max - 1e-9)
      << "device: " << outage_min << " s; node: cycle gap " << t.cycle_gap_max << " s, work "
      << t.work_max << " s";
  EXPECT_LE(span, outage_max - kWatchdogTimeout + 2.0 * t.cycle_gap_max + t.work_max + 1e-9)
      << "device: " << outage_max << " s; node: cycle gap " << t.cycle_gap_max << " s, work "
      << t.work_max << " s";
}

TEST_F(NodeLoopback, SigtermMidRunLosesNoRecordedCycle) {
  Process device = startDevice({"--setpoint-timeout", kHangTimeout});
  Process node = startNode({"--duration", "0", "--watchdog", kHangTimeout});
  // Let it ramp, tare and render until the writer has more than 500 steps in the partial CSV
  // (the header, the initial row and 501 rows), however long that takes on a busy machine.
  ASSERT_TRUE(waitFor([&] { return countLines(path("run.csv.partial")) >= 503; }, 60)) << nodeLog();
  kill(node.pid, SIGTERM);
  ASSERT_EQ(waitExit(node, 20), 0) << nodeLog();
  kill(device.pid, SIGTERM);
  EXPECT_EQ(waitExit(device, 10), 0);
  EXPECT_FALSE(fs::exists(path("run.csv.partial")));
  EXPECT_FALSE(fs::exists(path("run.wrench.csv.partial")));
  const std::string json = readText(path("run.json"));
  const double steps = jsonNumber(json, "rendering_cycles");
  EXPECT_GT(steps, 500);
  EXPECT_EQ(jsonNumber(json, "rows_written"), steps);
  EXPECT_EQ(jsonNumber(json, "records_dropped"), 0);
  EXPECT_EQ(static_cast<double>(readCsv(path("run.csv")).rows.size()), steps + 1);
  EXPECT_EQ(static_cast<double>(readCsv(path("run.wrench.csv")).rows.size()), steps);
  // Every step is there once, in order.
  const Csv csv = readCsv(path("run.csv"));
  for (std::size_t r = 2; r < csv.rows.size(); ++r) {
    ASSERT_NEAR(csv.at(r, "time_s") - csv.at(r - 1, "time_s"), 1e-3, 1e-9) << "row " << r;
  }
}

TEST_F(NodeLoopback, SilentDeviceFailsNamingItAndWritesNothing) {
  Process node = startNode({"--connect-timeout", "0.3"});
  EXPECT_EQ(waitExit(node, 20), 1);
  EXPECT_NE(nodeLog().find("no sample from udp:127.0.0.1:" + port_ + " within 0.3 s"),
            std::string::npos)
      << nodeLog();
  for (const char* f : {"run.csv", "run.csv.partial", "run.json", "run.wrench.csv"}) {
    EXPECT_FALSE(fs::exists(path(f))) << f;
  }
}

/// The local IPv4 addresses (host byte order) of the UDP sockets process `pid` has open, from
/// /proc/<pid>/fd and /proc/net/udp.
std::vector<std::uint32_t> udpLocalAddresses(pid_t pid) {
  std::vector<std::string> inodes;
  std::error_code ec;
  for (const auto& fd : fs::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec)) {
    const std::string target = fs::read_symlink(fd.path(), ec).string();
    if (target.rfind("socket:[", 0) == 0) inodes.push_back(target.substr(8, target.size() - 9));
  }
  std::vector<std::uint32_t> addresses;
  std::ifstream udp("/proc/net/udp");
  std::string line;
  std::getline(udp, line);  // header
  while (std::getline(udp, line)) {
    // sl local_address rem_address st tx_queue:rx_queue tr:tm->when retrnsmt uid timeout inode
    std::istringstream f(line);
    std::string sl, local, remote, st, queues, timer, retr, uid, timeout, inode;
    f >> sl >> local >> remote >> st >> queues >> timer >> retr >> uid >> timeout >> inode;
    if (std::find(inodes.begin(), inodes.end(), inode) == inodes.end()) continue;
    // The kernel prints the address as the 32-bit word in host order: 0100007F is 127.0.0.1.
    addresses.push_back(
        ntohl(static_cast<std::uint32_t>(std::stoul(local.substr(0, 8), nullptr, 16))));
  }
  return addresses;
}

// Issue 14: haptictwin-node bound 0.0.0.0 by default, reachable from every host on the LAN.
TEST_F(NodeLoopback, TheNodeBindsLoopbackByDefault) {
  Process node = startNode({"--connect-timeout", "20"});  // no device: it waits, then fails
  std::vector<std::uint32_t> addresses;
  ASSERT_TRUE(waitFor(
      [&] {
        addresses = udpLocalAddresses(node.pid);
        if (!addresses.empty()) return true;
        if (waitpid(node.pid, nullptr, WNOHANG) != node.pid) return false;
        node.pid = -1;  // exited before its socket was seen
        return true;
      },
      20))
      << nodeLog();
  ASSERT_FALSE(addresses.empty()) << nodeLog();
  for (const std::uint32_t a : addresses) EXPECT_EQ(a, 0x7F000001u) << std::hex << a;
}

}  // namespace
}  // namespace haptictwin
