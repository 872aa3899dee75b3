// Every JSON file the apps write parses, and carries the keys the docs name: the closed-loop
// summary, the batch sidecar and the node's sidecar; the node's report says the same in its JSON
// and its text.
#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <regex>
#include <sstream>

#include "batch_test_files.hpp"
#include "closed_loop_app.hpp"
#include "haptictwin/io/json.hpp"
#include "haptictwin/util/sha256.hpp"
#include "node_app.hpp"
#include "node_report.hpp"
#include "sidecar.hpp"

namespace haptictwin {
namespace {

Json readJson(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << path;
  return Json::parse(in);  // throws (and fails the test) if it is not JSON
}

/// The summary keys of docs/csv-schema.md's "JSON summary" table, as paths: "steps",
/// "felt_mass.start.min_kg", "joints[].q_min" (a row "`.x`" continues the last parent row).
std::vector<std::string> documentedSummaryKeys() {
  std::istringstream doc(
      test::readFile(std::string(HAPTICTWIN_SOURCE_DIR) + "/docs/csv-schema.md"));
  std::vector<std::string> keys;
  std::string line, parent;
  bool in_table = false;
  const std::regex key("`([.a-zA-Z_\\[\\]]+)`");
  while (std::getline(doc, line)) {
    if (line.rfind("## ", 0) == 0) in_table = line == "## JSON summary";
    if (!in_table || line.rfind("| `", 0) != 0) continue;
    const std::string first_cell = line.substr(0, line.find(" |", 2));
    for (auto it = std::sregex_iterator(first_cell.begin(), first_cell.end(), key);
         it != std::sregex_iterator(); ++it) {
      const std::string k = (*it)[1];
      if (k[0] == '.') {
        keys.push_back(parent + k);
      } else {
        keys.push_back(k);
        parent = k;
      }
    }
  }
  return keys;
}

/// True when `path` (as documentedSummaryKeys() writes them) is in `j`; "a[].b" is in j when
/// some element of j["a"] has "b" (continuous joints have no "lower").
bool hasPath(const Json& j, const std::string& path) {
  const auto dot = path.find('.');
  std::string head = path.substr(0, dot);
  const std::string rest = dot == std::string::npos ? "" : path.substr(dot + 1);
  const bool each = head.size() > 2 && head.compare(head.size() - 2, 2, "[]") == 0;
  if (each) head.resize(head.size() - 2);
  if (!j.is_object() || !j.contains(head)) return false;
  if (rest.empty()) return true;
  if (!each) return hasPath(j.at(head), rest);
  for (const Json& e : j.at(head)) {
    if (hasPath(e, rest)) return true;
  }
  return false;
}

void expectDocumentedSummary(const Json& summary, const std::string& file) {
  const std::vector<std::string> keys = documentedSummaryKeys();
  ASSERT_GT(keys.size(), 25u) << "the table of docs/csv-schema.md was not found";
  for (const std::string& k : keys) {
    if (k == "allocations_not_measured") continue;  // only when not measured
    // Only with a contact model (--scene or --self-collision): test_contact_apps checks them.
    if (k == "contact" || k.rfind("contact.", 0) == 0) continue;
    EXPECT_TRUE(hasPath(summary, k)) << file << " has no '" << k << "': " << summary.dump(2);
  }
  // Every tool counts the allocations of the thread that steps, around its steps (issue 22:
  // only haptictwin-run without a view did); the loop allocates nothing, so 0.
  ASSERT_TRUE(summary.contains("allocations_per_step")) << file;
  EXPECT_TRUE(summary.at("allocations_per_step").is_number()) << file << ": " << summary.dump(2);
  EXPECT_EQ(summary.at("allocations_per_step"), 0.0) << file;
  EXPECT_FALSE(summary.contains("allocations_not_measured")) << file;
}

// The keys of the sidecar that docs/batch.md names ("The sidecar records").
void expectSidecarKeys(const Json& sidecar, const std::string& file) {
  for (const char* k :
       {"job", "defined_at", "model_file", "model_sha256", "input", "input_sha256", "input_kind",
        "interpolation", "dt_s", "q0", "parameters", "settings", "outputs", "summary"}) {
    EXPECT_TRUE(sidecar.contains(k)) << file << " has no '" << k << "'";
  }
  EXPECT_EQ(sidecar.at("parameters").size(), 11u)
      << "the 7 parameters of the feel, max_force_N, max_moment_Nm, X_HR and X_EF";
  EXPECT_TRUE(sidecar.at("parameters").contains("max_force_N")) << file;
  EXPECT_TRUE(sidecar.at("parameters").contains("max_moment_Nm")) << file;
  expectDocumentedSummary(sidecar.at("summary"), file);
}

TEST(AppJson, TheClosedLoopSummaryCarriesTheDocumentedKeys) {
  const std::string dir = test::tempDir("app_json_closed_loop");
  const std::string ini =
      test::readFile(std::string(HAPTICTWIN_SOURCE_DIR) + "/apps/scara/scara.ini");
  const std::vector<const char*> argv = {"test",      "--name",     "t",    "--output-dir",
                                         dir.c_str(), "--duration", "0.3",  "--max-hand-force",
                                         "10",        "--plots",    "false"};
  ASSERT_EQ(app::runClosedLoopApp(static_cast<int>(argv.size()), const_cast<char**>(argv.data()),
                                  "test", "", ini),
            0);
  const Json summary = readJson(dir + "/t.json");
  expectDocumentedSummary(summary, "t.json");
  EXPECT_EQ(summary.at("steps"), 300);
  EXPECT_EQ(summary.at("model"), "scara");
}

TEST(AppJson, TheBatchSidecarCarriesTheDocumentedKeysAndVouches) {
  const std::string dir = test::tempDir("app_json_batch");
  writeWrenchLogCsv(dir + "/log.csv", test::tourLog(0.5));
  const app::BatchJob job = test::wrenchJob(dir, "replay", dir + "/log.csv");
  const app::JobResult r = app::runBatchJob(job, nullptr);
  ASSERT_TRUE(r.ok) << r.error;
  const Json sidecar = readJson(dir + "/replay.json");
  expectSidecarKeys(sidecar, "replay.json");
  EXPECT_EQ(sidecar.at("summary").at("steps"), r.steps);
  EXPECT_EQ(sidecar.at("output_sha256"), sha256HexOfFile(job.output)) << "the batch tool's only";
  EXPECT_TRUE(app::sidecarVouchesFor(dir + "/replay.json", job.output));
  // A sidecar that is not JSON (torn) vouches for nothing, even when it holds the right hash.
  const std::string torn = test::readFile(dir + "/replay.json");
  test::writeText(dir + "/torn.json", torn.substr(0, torn.find("\"summary\"")));
  EXPECT_FALSE(app::sidecarVouchesFor(dir + "/torn.json", job.output));
}

TEST(AppJson, TheNodeSidecarCarriesTheDocumentedKeys) {
  const std::string dir = test::tempDir("app_json_node");
  const std::string output = dir + "/live.csv";
  const std::vector<const char*> argv = {"test",  "--duration", "0.05",        "--realtime",
                                         "false", "--output",   output.c_str()};
  app::NodeOptions o;
  std::ostringstream out;
  ASSERT_TRUE(app::parseNodeOptions(static_cast<int>(argv.size()), argv.data(), o, out));
  const std::atomic<bool> stop{false};
  const app::NodeRunResult r = app::runNode(o, stop, out);
  ASSERT_EQ(r.exit_code, 0) << r.error << out.str();
  const Json sidecar = readJson(dir + "/live.json");
  expectSidecarKeys(sidecar, "live.json");
  // docs/node.md, "Outputs": the "node" object.
  const Json& node = sidecar.at("node");
  for (const char* k : {"device",
                        "rate_hz",
                        "sensor_reports",
                        "max_tracking_lag_s",
                        "max_pose_jump_m",
                        "max_pose_jump_rad",
                        "reconnect_timeout_s",
                        "device_lost",
                        "sched_fifo",
                        "mlockall",
                        "cycles",
                        "rendering_cycles",
                        "rows_written",
                        "device_restarts",
                        "watchdog_trips",
                        "replay_exact",
                        "bias",
                        "sensor",
                        "setpoint_limits",
                        "link",
                        "timing"}) {
    EXPECT_TRUE(node.contains(k)) << "no node." << k;
  }
  for (const char* k : {"received", "lost", "reconnects", "drain_limited", "kernel_drops",
                        "rejected_by_reason", "rejects", "refusals"}) {
    EXPECT_TRUE(node.at("link").contains(k)) << "no node.link." << k;
  }
  EXPECT_EQ(node.at("rendering_cycles"), 50);
  EXPECT_EQ(node.at("rows_written"), r.rows_written);
  EXPECT_EQ(node.at("timing").at("cycles"), r.cycles);
  EXPECT_EQ(node.at("bias").size(), 6u);
}

// The text report and the JSON are filled from one NodeReport: every counter the text prints is
// the JSON's. Distinct values, so that a counter printed in the wrong place is caught.
TEST(NodeReport, TheJsonAndTheTextAgreeOnTheCounters) {
  app::NodeReport r;
  r.device = "udp:127.0.0.1:9000";
  r.output = "run.csv";
  r.wrench_log = "run.wrench.csv";
  r.sidecar = "run.json";
  std::uint64_t next = 101;
  NodeCounters& c = r.counters;
  for (std::uint64_t* n : {&c.cycles,
                           &c.rendering_cycles,
                           &c.frozen_cycles,
                           &c.ramp_cycles,
                           &c.tare_cycles,
                           &c.connect_cycles,
                           &c.freezes,
                           &c.startup_restarts,
                           &c.device_restarts,
                           &c.pose_jumps,
                           &c.watchdog_trips,
                           &c.sensor_expired,
                           &c.device_stops,
                           &c.engine_failures,
                           &c.records_dropped,
                           &r.rows_written,
                           &r.sensor_not_finite,
                           &r.sensor_absurd,
                           &r.sensor_saturated,
                           &r.tare_restarts,
                           &r.step_limited,
                           &r.speed_limited,
                           &r.setpoints_rejected,
                           &r.link.received,
                           &r.link.lost,
                           &r.link.sent,
                           &r.link.sessions_started,
                           &r.link.hellos,
                           &r.link.hello_send_errors,
                           &r.link.reconnects,
                           &r.link.drain_limited,
                           &r.link.drain_bound,
                           &r.link.receive_buffer_bytes,
                           &r.link.kernel_drops}) {
    *n = next++;
  }
  r.realtime.fifo = true;
  r.has_round_trip = true;
  r.round_trip = {7, 120.5, 480.25, 900.0};
  const Json j = r.toJson();
  std::ostringstream text_stream;
  r.printText(text_stream);
  const std::string text = text_stream.str();
  // Each pattern captures one number of the text; the JSON path it must equal.
  const std::vector<std::pair<std::string, Json::json_pointer>> agree = {
      {"(\\d+) twin steps recorded", Json::json_pointer("/rendering_cycles")},
      {"\\((\\d+) rows \\+ the initial", Json::json_pointer("/rows_written")},
      {"(\\d+) connecting", Json::json_pointer("/connect_cycles")},
      {"(\\d+) ramping", Json::json_pointer("/ramp_cycles")},
      {"(\\d+) taring", Json::json_pointer("/tare_cycles")},
      {"(\\d+) frozen cycles", Json::json_pointer("/frozen_cycles")},
      {"(\\d+) freezes", Json::json_pointer("/freezes")},
      {"(\\d+) watchdog", Json::json_pointer("/watchdog_trips")},
      {"(\\d+) sensor,", Json::json_pointer("/sensor_expired")},
      {"(\\d+) device,", Json::json_pointer("/device_stops")},
      {"(\\d+) engine\\)", Json::json_pointer("/engine_failures")},
      {"(\\d+) start-up restarts", Json::json_pointer("/startup_restarts")},
      {"(\\d+) device restarts", Json::json_pointer("/device_restarts")},
      {"(\\d+) pose jumps", Json::json_pointer("/pose_jumps")},
      {"(\\d+) not finite", Json::json_pointer("/sensor/not_finite")},
      {"(\\d+) absurd", Json::json_pointer("/sensor/absurd")},
      {"(\\d+) saturated", Json::json_pointer("/sensor/saturated")},
      {"acted (\\d+) \\(step\\)", Json::json_pointer("/setpoint_limits/step_limited")},
      {"(\\d+) \\(speed\\)", Json::json_pointer("/setpoint_limits/speed_limited")},
      {"(\\d+) samples", Json::json_pointer("/link/received")},
      {"(\\d+) lost", Json::json_pointer("/link/lost")},
      {"(\\d+) setpoints sent", Json::json_pointer("/link/sent")},
      {"p50 ([0-9.]+) us, p99 [0-9.]+ us;", Json::json_pointer("/link/round_trip/p50_us")},
      {"p50 [0-9.]+ us, p99 ([0-9.]+) us;", Json::json_pointer("/link/round_trip/p99_us")},
      {"(\\d+) sessions", Json::json_pointer("/link/sessions_started")},
      {"(\\d+) hellos", Json::json_pointer("/link/hellos")},
      {"\\((\\d+) not sent\\)", Json::json_pointer("/link/hello_send_errors")},
      {"(\\d+) reconnects", Json::json_pointer("/link/reconnects")},
      {"(\\d+) cycles at the drain bound", Json::json_pointer("/link/drain_limited")},
      {"\\((\\d+) datagrams", Json::json_pointer("/link/drain_bound")},
      {"receive buffer (\\d+) bytes", Json::json_pointer("/link/receive_buffer_bytes")},
      {"(\\d+) kernel drops", Json::json_pointer("/link/kernel_drops")},
  };
  for (const auto& [pattern, pointer] : agree) {
    std::smatch m;
    ASSERT_TRUE(std::regex_search(text, m, std::regex(pattern))) << pattern << " in\n" << text;
    EXPECT_EQ(std::stod(m[1]), j.at(pointer).get<double>()) << pointer.to_string() << "\n" << text;
  }
  EXPECT_NE(text.find("SCHED_FIFO yes, mlockall no"), std::string::npos) << text;
  EXPECT_EQ(j.at("sched_fifo"), true);
  EXPECT_EQ(j.at("mlockall"), false);
  EXPECT_EQ(j.at("replay_exact"), false) << "freezes, restarts and jumps are not replayable";
  EXPECT_EQ(j.at("timing").at("cycles"), 0);
}

}  // namespace
}  // namespace haptictwin
