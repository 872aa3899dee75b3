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
#include <random>
#include <regex>
#include <sstream>
#include <thread>
#include <utility>

#include "haptictwin/io/json.hpp"
#include "haptictwin/node/haptic_device.hpp"
#include "haptictwin/node/protocol.hpp"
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

/// The first value named `key` in `j` or below it, in document order; null when there is none.
const Json* findKey(const Json& j, const std::string& key) {
  if (!j.is_structured()) return nullptr;
  if (j.is_object() && j.contains(key)) return &j.at(key);
  for (const Json& child : j) {
    if (const Json* found = findKey(child, key)) return found;
  }
  return nullptr;
}

/// The node's sidecar "node" object; fails the test (parse_error) when the text is not JSON.
Json nodeJson(const std::string& json) {
  return Json::parse(json).at("node");
}

/// The number named `key` in the sidecar's "node" object (the first, at any depth); NaN when
/// absent.
double jsonNumber(const std::string& json, const std::string& key) {
  const Json node = nodeJson(json);
  const Json* v = findKey(node, key);
  return v && v->is_number() ? v->get<double>() : NAN;
}

/// The number `key` of the (first) object named `object` in the sidecar's "node" object.
double jsonNumberIn(const std::string& json, const std::string& object, const std::string& key) {
  const Json node = nodeJson(json);
  const Json* o = findKey(node, object);
  if (!o || !o->is_object() || !o->contains(key) || !o->at(key).is_number()) return NAN;
  return o->at(key).get<double>();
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
  t.skipped = jsonNumberIn(json, "timing", "skipped_cycles");
  return t;
}

/// A UDP counter of the whole machine from /proc/net/snmp (NaN when unreadable): RcvbufErrors
/// (datagrams dropped for a full receive buffer), NoPorts (datagrams no socket would take).
double readUdpCounter(const std::string& counter) {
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
    if (name == counter) return std::stod(value);
  }
  return NAN;
}

double readUdpReceiveBufferErrors() {
  return readUdpCounter("RcvbufErrors");
}

/// The number before `label` in text (the first match of "<n> label"); NaN when absent.
double countBefore(const std::string& text, const std::string& label) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex("([0-9]+) " + label))) return NAN;
  return std::stod(m[1]);
}

/// Bytes waiting in the receive queue of the UDP socket bound to `port` (from /proc/net/udp);
/// -1 when there is none.
long udpReceiveQueue(std::uint16_t port) {
  std::ifstream udp("/proc/net/udp");
  std::string line;
  std::getline(udp, line);  // header
  while (std::getline(udp, line)) {
    // sl local_address rem_address st tx_queue:rx_queue ...
    std::istringstream f(line);
    std::string sl, local, remote, st, queues;
    f >> sl >> local >> remote >> st >> queues;
    if (std::stoul(local.substr(local.find(':') + 1), nullptr, 16) != port) continue;
    return std::stol(queues.substr(queues.find(':') + 1), nullptr, 16);
  }
  return -1;
}

/// Packets the kernel dropped from its per-CPU input backlog before any socket saw them
/// (/proc/net/softnet_stat, second column, all CPUs; machine-wide).
double readBacklogDrops() {
  std::ifstream in("/proc/net/softnet_stat");
  double sum = 0.0;
  for (std::string line; std::getline(in, line);) {
    std::istringstream f(line);
    std::string processed, dropped;
    f >> processed >> dropped;
    sum += static_cast<double>(std::stoul(dropped, nullptr, 16));
  }
  return sum;
}

/// A third process on this host, as the issue's probe was: its own socket, sending what it
/// likes to the device and to the node. Every datagram it sends is counted.
class Intruder {
 public:
  /// A setpoint 0.3 m from where the robot works, of `session`; with a random tag if `tag`.
  std::size_t setpoint(std::uint64_t session, std::uint64_t seq, bool tag,
                       NodeState state = NodeState::kRendering) {
    SetpointPacket p;
    p.session = session;
    p.sequence = seq;
    p.t_node_ns = 1;
    p.X_HF_setpoint.translation() << 0.6, 0.3, 0.2;
    p.node_state = static_cast<std::uint32_t>(state);
    return finish(encode(p, buf_.data(), buf_.size()), tag);
  }
  /// A reading of 900 N (the probe's: it became 150 N at the twin after saturation).
  std::size_t reading(std::uint64_t session, std::uint64_t seq, bool tag) {
    SensorPacket p;
    p.session = session;
    p.sequence = seq;
    p.wrench_F_H[0] = 900.0;
    p.status = SensorPacket::kDeviceReady;
    return finish(encode(p, buf_.data(), buf_.size()), tag);
  }
  std::size_t hello(bool tag) {
    HelloPacket p;
    p.sequence = ++hellos_sent;
    for (auto& b : p.node_nonce) b = static_cast<std::uint8_t>(rng_());
    return finish(encode(p, buf_.data(), buf_.size()), tag);
  }
  /// Sends the packet just built (or `bytes`) to `to`; counts it in `count` if it left.
  void send(const UdpEndpoint& to, std::size_t n, double& count) {
    if (socket.sendTo(to, buf_.data(), n)) ++count;
  }
  void send(const UdpEndpoint& to, const std::vector<std::uint8_t>& bytes, double& count) {
    if (socket.sendTo(to, bytes.data(), bytes.size())) ++count;
  }
  std::vector<std::uint8_t> last(std::size_t n) const {
    return {buf_.begin(), buf_.begin() + static_cast<long>(n)};
  }
  std::uint64_t random() { return rng_() | 1u; }

  UdpSocket socket = UdpSocket::bind("127.0.0.1", 0);
  std::uint64_t hellos_sent = 0;

 private:
  std::size_t finish(std::size_t n, bool tag) {
    if (!tag) return n;
    buf_[kHeaderFlagsOffset] |= kFlagTagged;  // a tag of the right size, but not of the key
    for (std::size_t i = 0; i < kTagSize; ++i) buf_[n + i] = static_cast<std::uint8_t>(rng_());
    return n + kTagSize;
  }
  std::array<std::uint8_t, kMaxPacketSize> buf_{};
  std::mt19937_64 rng_{14};
};

std::uint16_t freePort() {
  return UdpSocket::bind("127.0.0.1", 0).getLocalPort();
}

class NodeLoopback : public ::testing::Test {
 protected:
  /// The test's name, '/' of a parameterised one replaced, for a directory name.
  static std::string testName() {
    std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::replace(name.begin(), name.end(), '/', '_');
    return name;
  }
  void SetUp() override {
    // Per process too: other checkouts on this machine run the same tests at the same time.
    dir_ = fs::temp_directory_path() /
           ("haptictwin_loopback_" + testName() + "_" + std::to_string(::getpid()));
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
    // A stall of the node longer than the device's session timeout (0.5 s by default) would end
    // its session and restart it: only the tests about sessions set it.
    if (std::find(extra.begin(), extra.end(), "--session-timeout") == extra.end()) {
      args.insert(args.end(), {"--session-timeout", kHangTimeout});
    }
    args.insert(args.end(), extra.begin(), extra.end());
    return spawn(args, path("device.log"));
  }
  Process startNode(std::vector<std::string> extra) {
    std::vector<std::string> args = {HAPTICTWIN_NODE, "--device", "udp:127.0.0.1:" + port_,
                                     "--output", path("run.csv")};
    // A stall of the device longer than the node's reconnect timeout (1 s by default) would
    // make the node start a new session: only the tests about it set it.
    if (std::find(extra.begin(), extra.end(), "--reconnect-timeout") == extra.end()) {
      args.insert(args.end(), {"--reconnect-timeout", kHangTimeout});
    }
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
  EXPECT_EQ(nodeJson(json).at("replay_exact"), false);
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
  EXPECT_NE(nodeLog().find("no usable sample from udp:127.0.0.1:" + port_ + " within 0.3 s"),
            std::string::npos)
      << nodeLog();
  for (const char* f : {"run.csv", "run.csv.partial", "run.json", "run.wrench.csv"}) {
    EXPECT_FALSE(fs::exists(path(f))) << f;
  }
}

/// The largest distance (m) between the setpoint the node sent and the robot's actual position
/// over the recorded rows: a robot that followed anyone else, or a rendering that started with
/// a jump, shows here.
double maxTrackingError(const Csv& csv) {
  double worst = 0.0;
  for (std::size_t r = 1; r < csv.rows.size(); ++r) {
    const double dx = csv.at(r, "p_HF_sent_x") - csv.at(r, "p_HF_actual_x");
    const double dy = csv.at(r, "p_HF_sent_y") - csv.at(r, "p_HF_actual_y");
    const double dz = csv.at(r, "p_HF_sent_z") - csv.at(r, "p_HF_actual_z");
    worst = std::max(worst, std::sqrt(dx * dx + dy * dy + dz * dz));
  }
  return worst;
}

/// The tracking bound of TenSecondClosedLoopReplaysBitExactlyInBatch (m): the simulated robot
/// (10 Hz, 4 ms delay) stays within it of the node's setpoint while following the hand.
constexpr double kTrackingBound = 0.02;

// Issue 14's probe: a third process drove the device (893 setpoints followed, the robot 0.13 m
// from the node's setpoint), received half the sensor stream, and one spoofed reading of 900 N
// reached the twin. Now: valid-looking setpoints of guessed sessions, replays of a previous
// session's capture, Hellos, readings to the node and a flood of both ports have no effect on
// the bound session, and every datagram is counted: by the device per reason, by the kernel
// (the node's connected socket; NoPorts) or as a kernel drop for a full queue.
class NodeLoopbackIntruder : public NodeLoopback, public ::testing::WithParamInterface<bool> {};

TEST_P(NodeLoopbackIntruder, HasNoEffectOnTheBoundSessionAndIsCountedByReason) {
  const bool keyed = GetParam();
  std::vector<std::string> key;
  if (keyed) {
    std::ofstream(path("key"))
        << "00112233445566778899aabbccddeeff00112233445566778899aabbccddeeff\n";
    fs::permissions(path("key"), fs::perms::owner_read | fs::perms::owner_write);
    key = {"--key-file", path("key")};
  }
  // No --exit-on-stop: the device reads until its queue is empty, then the test ends it, so
  // that every datagram sent to it is accounted for.
  // The session timeout ends the previous session before the node binds; 1 s: far above a
  // stall of the node on a busy machine, which would end the node's session too.
  std::vector<std::string> device_args = {"--setpoint-timeout", kHangTimeout, "--session-timeout",
                                          "1"};
  device_args.insert(device_args.end(), key.begin(), key.end());
  Process device = startDevice(device_args);
  const UdpEndpoint device_at =
      UdpSocket::resolve("127.0.0.1", static_cast<std::uint16_t>(std::stoi(port_)));
  Intruder intruder;
  double to_device = 0, to_node = 0;
  std::vector<std::vector<std::uint8_t>> captured_setpoints, captured_samples;
  std::array<std::uint8_t, kMaxPacketSize + 1> in{};
  // Every datagram counted as sent must find the device's socket: wait until it listens.
  ASSERT_TRUE(waitFor(
      [&] { return readText(path("device.log")).find("listening on") != std::string::npos; }, 20));
  if (!keyed) {
    // A previous session (the intruder's own, as a node), captured: its setpoints, holding the
    // robot still (connecting), and the samples the device sent it. It then goes silent and the
    // device's binding ends after --session-timeout.
    WelcomePacket welcome;
    ASSERT_TRUE(waitFor(
        [&] {
          intruder.send(device_at, intruder.hello(false), to_device);
          if (!intruder.socket.waitReadable(0.1)) return false;
          const long n = intruder.socket.receive(in.data(), in.size());
          return n > 0 &&
                 decode(in.data(), static_cast<std::size_t>(n), welcome) == DecodeStatus::kOk;
        },
        20))
        << readText(path("device.log"));
    for (std::uint64_t k = 1; k <= 20; ++k) {
      const std::size_t n = intruder.setpoint(welcome.session, k, false, NodeState::kConnecting);
      captured_setpoints.push_back(intruder.last(n));
      intruder.send(device_at, n, to_device);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    while (intruder.socket.waitReadable(0.05)) {
      const long n = intruder.socket.receive(in.data(), in.size());
      if (n > 0 && peekType(in.data(), static_cast<std::size_t>(n)) == PacketType::kSensor) {
        captured_samples.emplace_back(in.begin(), in.begin() + n);
      }
    }
    ASSERT_FALSE(captured_samples.empty()) << "the device sent its previous node no sample";
  }
  const std::uint16_t node_port = freePort();
  const UdpEndpoint node_at{0x7F000001u, node_port};
  std::vector<std::string> node_args = {"--duration", "4",
                                        "--watchdog", kHangTimeout,
                                        "--bind",     "127.0.0.1:" + std::to_string(node_port)};
  node_args.insert(node_args.end(), key.begin(), key.end());
  const double no_ports_before = readUdpCounter("NoPorts");
  const double backlog_drops_before = readBacklogDrops();
  Process node = startNode(node_args);
  // The attack starts once the node renders (the header, the initial row and 200 rows).
  ASSERT_TRUE(waitFor([&] { return countLines(path("run.csv.partial")) >= 202; }, 60)) << nodeLog();
  for (int round = 0; round < 10; ++round) {
    for (int k = 0; k < 20; ++k) {
      intruder.send(device_at, intruder.setpoint(intruder.random(), 1 + k, keyed && k % 2),
                    to_device);
      intruder.send(node_at, intruder.reading(intruder.random(), 1 + k, keyed && k % 2), to_node);
    }
    for (const auto& bytes : captured_setpoints) intruder.send(device_at, bytes, to_device);
    for (const auto& bytes : captured_samples) intruder.send(node_at, bytes, to_node);
    for (int k = 0; k < 2; ++k) intruder.send(device_at, intruder.hello(false), to_device);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  // The flood: as fast as this thread can send, to both ports.
  for (int k = 0; k < 20000; ++k) {
    intruder.send(device_at, intruder.setpoint(intruder.random(), 1, false), to_device);
    intruder.send(node_at, intruder.reading(intruder.random(), 1, false), to_node);
  }
  ASSERT_EQ(waitExit(node, 60), 0) << nodeLog();
  const std::uint16_t device_port = static_cast<std::uint16_t>(std::stoi(port_));
  ASSERT_TRUE(waitFor([&] { return udpReceiveQueue(device_port) == 0; }, 20));
  kill(device.pid, SIGTERM);
  ASSERT_EQ(waitExit(device, 10), 0) << readText(path("device.log"));
  // What the intruder heard back: the refusals of its Hellos and of its guessed sessions.
  std::array<double, kMaxRefuseReason + 1> heard{};
  while (intruder.socket.waitReadable(0.05)) {
    RefusePacket refusal;
    const long n = intruder.socket.receive(in.data(), in.size());
    if (n > 0 && decode(in.data(), static_cast<std::size_t>(n), refusal) == DecodeStatus::kOk) {
      ++heard[static_cast<std::size_t>(refusal.reason)];
    }
  }
  const double no_ports = readUdpCounter("NoPorts") - no_ports_before;
  const double backlog_drops = readBacklogDrops() - backlog_drops_before;
  const std::string json = readText(path("run.json"));
  const std::string device_log = readText(path("device.log"));

  // The node: one session, nothing foreign in its queue, the session ran to its end.
  EXPECT_EQ(jsonNumber(json, "rendering_cycles"), 4000);
  EXPECT_EQ(jsonNumber(json, "device_restarts"), 0);
  EXPECT_EQ(jsonNumber(json, "pose_jumps"), 0);
  EXPECT_EQ(jsonNumberIn(json, "link", "sessions_started"), 1);
  EXPECT_EQ(jsonNumberIn(json, "link", "rejected_total"), 0) << "nothing foreign was queued";
  EXPECT_EQ(jsonNumberIn(json, "link", "kernel_drops"), 0);
  // The kernel dropped the intruder's datagrams to the node (machine-wide counter: others add).
  std::cout << "[ measured ] intruder: " << to_device << " datagrams to the device, " << to_node
            << " to the node; NoPorts +" << no_ports << "\n";
  EXPECT_GE(no_ports, to_node);
  // Every sample of the session the node took arrived in order: none lost (but for what the
  // kernel dropped, for a full queue or a full input backlog), none duplicated or stale.
  EXPECT_LE(jsonNumberIn(json, "link", "lost"),
            jsonNumberIn(json, "link", "kernel_drops") + backlog_drops);
  EXPECT_EQ(jsonNumberIn(json, "link", "duplicates") + jsonNumberIn(json, "link", "stale"), 0);
  // No intruder reading reached the twin, no intruder setpoint moved the robot.
  EXPECT_EQ(jsonNumberIn(json, "sensor", "saturated"), 0);
  const Csv csv = readCsv(path("run.csv"));
  std::size_t intruder_rows = 0;
  for (std::size_t r = 1; r < csv.rows.size(); ++r)
    intruder_rows += csv.at(r, "f_raw_F_H_x") == 900.0;
  EXPECT_EQ(intruder_rows, 0u);
  EXPECT_LT(maxTrackingError(csv), kTrackingBound);

  // The device: every datagram sent to it was used, answered or left unanswered (a Hello: a
  // busy the rate limit silenced) or rejected by reason, or dropped by the kernel for its full
  // queue (its count) or a full input backlog (machine-wide).
  const double used = countBefore(device_log, "setpoints used");
  const double rejected = countBefore(device_log, "rejected \\(");
  const double answered = countBefore(device_log, "hellos answered");
  const double unanswered = countBefore(device_log, "unanswered");  // busy, rate-limited
  const double dropped = countBefore(device_log, "kernel drops");
  const double node_sent =
      jsonNumberIn(json, "link", "sent") + jsonNumberIn(json, "link", "hellos");
  const double arrived = used + rejected + answered + unanswered + dropped;
  std::cout << "[ measured ] device: " << used << " used, " << rejected << " rejected, " << answered
            << " hellos answered, " << unanswered << " unanswered, " << dropped << " kernel drops; "
            << backlog_drops << " backlog drops on the machine\n";
  EXPECT_LE(arrived, to_device + node_sent) << device_log;
  EXPECT_GE(arrived, to_device + node_sent - backlog_drops) << device_log;
  if (keyed) {
    EXPECT_GT(countBefore(device_log, "bad tag"), 0) << device_log;
    EXPECT_GT(countBefore(device_log, "no tag but this side has a key"), 0) << device_log;
    EXPECT_EQ(countBefore(device_log, "sessions bound"), 1);
  } else {
    EXPECT_GT(countBefore(device_log, "wrong session"), 0) << device_log;
    // Every Hello was answered (Welcome, or busy) or left unanswered (busy, rate-limited), none
    // bound while the node was: two sessions, the previous one and the node's. Busy has its own
    // budget, so each round's guessed-session setpoints (refused first) never silence it: the
    // intruder is told why it cannot bind, at least once, and heard every busy the device sent.
    const double busy = countBefore(device_log, "busy");
    EXPECT_GT(busy, 0) << device_log;
    EXPECT_EQ(heard[static_cast<std::size_t>(RefuseReason::kBusy)], busy) << device_log;
    const double hellos =
        static_cast<double>(intruder.hellos_sent) + jsonNumberIn(json, "link", "hellos");
    EXPECT_LE(answered + unanswered, hellos);
    EXPECT_GE(answered + unanswered, hellos - dropped);
    EXPECT_EQ(countBefore(device_log, "sessions bound"), 2)
        << "the previous session and the node's";
  }
}

INSTANTIATE_TEST_SUITE_P(WithAndWithoutAKey, NodeLoopbackIntruder, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& p) {
                           return std::string(p.param ? "Keyed" : "Plain");
                         });

/// Checks a session with one device restart in it: one restart counted, no pose jump, the
/// robot never farther than the tracking bound from the setpoint in any recorded row, and
/// rendering resumed at the twin's pose after a new ramp and tare (one gap in the cycles).
/// `watchdog_s` is the node's --watchdog.
void expectOneRestartWithoutAJump(const std::string& json, const Csv& csv, double steps,
                                  double watchdog_s) {
  EXPECT_EQ(jsonNumber(json, "rendering_cycles"), steps);
  EXPECT_EQ(jsonNumber(json, "device_restarts"), 1);
  EXPECT_EQ(jsonNumber(json, "pose_jumps"), 0);
  EXPECT_EQ(jsonNumber(json, "startup_restarts"), 0);
  EXPECT_EQ(jsonNumberIn(json, "link", "sessions_started"), 2);
  EXPECT_EQ(nodeJson(json).at("replay_exact"), false);
  // Two tares: the first and the one after the restart. A tare completes when its samples' time
  // reaches 0.5 s, and its first sample's time reaches back to the sample before the tare: up to
  // the watchdog earlier (a longer gap is stale, a start-up restart, refused above). So each
  // tare takes at least 0.5 s less that credit, less the one cycle the credit always includes.
  const double credit_cycles = std::min(watchdog_s, 0.5) / kPeriod;
  EXPECT_GE(jsonNumber(json, "tare_cycles"), 2 * (0.5 / kPeriod - credit_cycles + 1));
  ASSERT_EQ(static_cast<double>(csv.rows.size()), steps + 1);
  EXPECT_LT(maxTrackingError(csv), kTrackingBound);
  // The restart's gap: the longest in the cycle column; after it the robot is where the twin
  // stopped (its setpoint in the row before), within the ramp's tolerance plus 1 mm as in
  // TenSecondClosedLoopReplaysBitExactlyInBatch.
  std::size_t after = 0;
  double longest = 0.0;
  for (std::size_t r = 2; r < csv.rows.size(); ++r) {
    const double gap = csv.at(r, "cycle") - csv.at(r - 1, "cycle");
    if (gap > longest) {
      longest = gap;
      after = r;
    }
  }
  ASSERT_GT(after, 0u);
  EXPECT_GE(longest, 0.5 / kPeriod) << "the gap holds at least a tare";
  const double dx = csv.at(after, "p_HF_actual_x") - csv.at(after - 1, "p_HF_setpoint_x");
  const double dy = csv.at(after, "p_HF_actual_y") - csv.at(after - 1, "p_HF_setpoint_y");
  const double dz = csv.at(after, "p_HF_actual_z") - csv.at(after - 1, "p_HF_setpoint_z");
  EXPECT_LT(std::sqrt(dx * dx + dy * dy + dz * dz), 0.002 + 1e-3) << "row " << after;
}

// Issue 14: after a device restart the node went straight back to rendering, its setpoint
// 7.6 cm from the robot. --restart-at forgets the session as a process restart does; the
// robot comes back 4 cm away (--restart-offset), as the probe's did.
TEST_F(NodeLoopback, ADeviceRestartLeadsToARampAndATareNeverToAJump) {
  Process device = startDevice({"--exit-on-stop", "--setpoint-timeout", kHangTimeout,
                                "--restart-at", "1", "--restart-offset", "0.04,0,0,0,0,0"});
  Process node = startNode({"--duration", "3", "--watchdog", kHangTimeout});
  ASSERT_EQ(waitExit(node, 60), 0) << nodeLog();
  ASSERT_EQ(waitExit(device, 10), 0);
  const std::string device_log = readText(path("device.log"));
  EXPECT_EQ(countBefore(device_log, "restarts"), 1) << device_log;
  EXPECT_EQ(countBefore(device_log, "sessions bound"), 2) << device_log;
  expectOneRestartWithoutAJump(readText(path("run.json")), readCsv(path("run.csv")), 3000,
                               std::stod(kHangTimeout));
}

// The same with a real process: the device killed mid-session and started again on its port.
TEST_F(NodeLoopback, AKilledAndRestartedDeviceProcessIsANewSession) {
  Process first = startDevice({"--setpoint-timeout", kHangTimeout});
  // The watchdog freezes the twin while no device runs (the robot reports nothing then).
  Process node = startNode({"--duration", "3", "--watchdog", "0.05"});
  ASSERT_TRUE(waitFor([&] { return countLines(path("run.csv.partial")) >= 802; }, 60)) << nodeLog();
  kill(first.pid, SIGKILL);
  waitExit(first, 10);
  Process second = startDevice({"--exit-on-stop", "--setpoint-timeout", kHangTimeout});
  ASSERT_EQ(waitExit(node, 60), 0) << nodeLog();
  ASSERT_EQ(waitExit(second, 10), 0);
  expectOneRestartWithoutAJump(readText(path("run.json")), readCsv(path("run.csv")), 3000, 0.05);
}

// A device that dies for good mid-session: the node reconnects, waits --connect-timeout, then
// ends the run with a failure, the session recorded up to the loss (never a wait without end).
TEST_F(NodeLoopback, ADeviceKilledForGoodEndsTheRunKeepingItsRecording) {
  Process device = startDevice({"--setpoint-timeout", kHangTimeout});
  Process node = startNode({"--duration", "30", "--watchdog", "0.05", "--reconnect-timeout", "0.2",
                            "--connect-timeout", "1"});
  ASSERT_TRUE(waitFor([&] { return countLines(path("run.csv.partial")) >= 802; }, 60)) << nodeLog();
  kill(device.pid, SIGKILL);
  waitExit(device, 10);
  ASSERT_EQ(waitExit(node, 60), 1) << nodeLog();
  EXPECT_NE(nodeLog().find("the device was lost after"), std::string::npos) << nodeLog();
  EXPECT_NE(nodeLog().find("within 1 s (--connect-timeout)"), std::string::npos) << nodeLog();
  const Csv csv = readCsv(path("run.csv"));
  EXPECT_GE(csv.rows.size(), 801u);  // every row recorded before the loss is published
  const std::string json = readText(path("run.json"));
  EXPECT_EQ(nodeJson(json).at("device_lost"), true) << json;
  EXPECT_TRUE(fs::exists(path("run.wrench.csv")));
}

// A node that crashes and starts again (a new process, a new port) is refused as busy until the
// device's session timeout ends the old binding, then binds, ramps, tares and renders.
TEST_F(NodeLoopback, ARestartedNodeBindsAfterTheDevicesSessionTimeout) {
  Process device = startDevice(
      {"--exit-on-stop", "--setpoint-timeout", kHangTimeout, "--session-timeout", "0.3"});
  Process first = startNode({"--duration", "0", "--watchdog", kHangTimeout});
  ASSERT_TRUE(waitFor([&] { return countLines(path("run.csv.partial")) >= 202; }, 60)) << nodeLog();
  kill(first.pid, SIGKILL);
  waitExit(first, 10);
  Process second = spawn({HAPTICTWIN_NODE, "--device", "udp:127.0.0.1:" + port_, "--output",
                          path("again.csv"), "--duration", "1", "--watchdog", kHangTimeout},
                         path("again.log"));
  ASSERT_EQ(waitExit(second, 60), 0) << readText(path("again.log"));
  ASSERT_EQ(waitExit(device, 10), 0);
  const std::string json = readText(path("again.json"));
  EXPECT_EQ(jsonNumber(json, "rendering_cycles"), 1000);
  EXPECT_EQ(jsonNumberIn(json, "link", "sessions_started"), 1);
  EXPECT_EQ(jsonNumber(json, "device_restarts"), 0);
  const std::string device_log = readText(path("device.log"));
  EXPECT_EQ(countBefore(device_log, "sessions bound"), 2) << device_log;
  EXPECT_EQ(countBefore(device_log, "ended"), 1) << "the crashed node's, by the timeout";
}

// A key file that others may read is refused before anything is sent, saying how to fix it;
// a key with the in-process device is refused as meaningless.
TEST_F(NodeLoopback, AKeyFileOthersCanReadIsRefused) {
  std::ofstream(path("key")) << "00112233445566778899aabbccddeeff\n";
  fs::permissions(path("key"), fs::perms::owner_read | fs::perms::owner_write |
                                   fs::perms::group_read | fs::perms::others_read);
  Process node = startNode({"--key-file", path("key")});
  EXPECT_EQ(waitExit(node, 20), 2);
  EXPECT_NE(nodeLog().find("run: chmod 600 " + path("key")), std::string::npos) << nodeLog();
  Process simulated = spawn({HAPTICTWIN_NODE, "--device", "simulated", "--key-file", path("key"),
                             "--output", path("run.csv")},
                            path("node.log"));
  EXPECT_EQ(waitExit(simulated, 20), 2);
  EXPECT_NE(nodeLog().find("--key-file authenticates the UDP link"), std::string::npos)
      << nodeLog();
  EXPECT_FALSE(fs::exists(path("run.csv")));
}

// A key on one side only never binds, and the node says why when it gives up.
TEST_F(NodeLoopback, AKeyOnTheDeviceOnlyIsReportedWithTheFix) {
  std::ofstream(path("key")) << "00112233445566778899aabbccddeeff\n";
  fs::permissions(path("key"), fs::perms::owner_read | fs::perms::owner_write);
  Process device = startDevice({"--key-file", path("key")});
  Process node = startNode({"--connect-timeout", "1"});
  EXPECT_EQ(waitExit(node, 20), 1);
  EXPECT_NE(nodeLog().find("the device refused: the device has a key and the datagram had no "
                           "tag; give the node the device's --key-file"),
            std::string::npos)
      << nodeLog();
  kill(device.pid, SIGTERM);
  EXPECT_EQ(waitExit(device, 10), 0);
  EXPECT_GT(countBefore(readText(path("device.log")), "no tag but this side has a key"), 0)
      << readText(path("device.log"));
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
