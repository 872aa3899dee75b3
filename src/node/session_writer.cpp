#include "haptictwin/node/session_writer.hpp"

#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "haptictwin/io/pose_columns.hpp"
#include "haptictwin/io/session_summary.hpp"
#include "haptictwin/io/timed_csv.hpp"
#include "haptictwin/io/trajectory_recorder.hpp"

namespace haptictwin {
namespace {

std::string partial(const std::string& path) {
  return path + ".partial";
}

void openOrThrow(std::ofstream& out, const std::string& path) {
  out.open(partial(path), std::ios::out | std::ios::trunc);
  if (!out) {
    throw std::runtime_error("cannot create " + partial(path) + ": " + std::strerror(errno));
  }
}

}  // namespace

const std::vector<std::string>& SessionWriter::nodeColumns() {
  static const std::vector<std::string> cols = [] {
    std::vector<std::string> c = {"wall_time_s", "cycle", "node_state", "sensor_status"};
    appendPoseColumns(c, "HF_sent");
    for (const char* a : {"x", "y", "z"}) c.push_back(std::string("f_raw_F_H_") + a);
    for (const char* a : {"x", "y", "z"}) c.push_back(std::string("m_raw_F_H_") + a);
    return c;
  }();
  return cols;
}

SessionWriter::SessionWriter(const Twin& twin, const std::string& csv_path,
                             const std::string& wrench_log_path, double dt_s,
                             std::size_t ring_capacity, bool with_contact)
    : n_(twin.getModel().getNumJoints()),
      with_contact_(with_contact),
      dt_(dt_s),
      csv_path_(csv_path),
      log_path_(wrench_log_path),
      ring_(ring_capacity) {
  openOrThrow(csv_, csv_path_);
  try {
    openOrThrow(log_, log_path_);
  } catch (...) {
    csv_.close();
    std::remove(partial(csv_path_).c_str());
    throw;
  }
  // The same header as the batch tool's target-path jobs, then ours.
  const TrajectoryRecorder layout(twin.getModel(), 0, true, with_contact_);
  bool first = true;
  for (const std::string& c : layout.getColumnNames()) {
    csv_ << (first ? "" : ",") << c;
    first = false;
  }
  for (const std::string& c : nodeColumns()) csv_ << ',' << c;
  csv_ << '\n';
  first = true;
  for (const std::string& c : wrenchLogColumns()) {
    log_ << (first ? "" : ",") << c;
    first = false;
  }
  log_ << '\n';
  // The initial row, as the batch tool writes it: state at rest, zero wrench, actual = setpoint.
  NodeRecord r;
  r.twin_time_s = twin.getTime();
  for (int i = 0; i < n_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    r.q[k] = twin.getQ()[i];
    r.qd[k] = twin.getQd()[i];
    r.limit[k] = static_cast<std::int8_t>(twin.getLimitStates()[k]);
  }
  const ContactReport& contact = twin.getEngine().getContactReport();
  r.contact_count = contact.count;
  r.contact_max_penetration_m = contact.max_penetration_m;
  r.contact_normal_force_N = contact.normal_force_N;
  storePose(twin.getX_RE(), r.X_RE);
  storePose(twin.getX_HF_setpoint(), r.X_HF_setpoint);
  r.X_HF_sent = r.X_HF_actual = r.X_HF_setpoint;
  writeRecord(r);
}

SessionWriter::~SessionWriter() {
  if (!finished_) abandon();
}

void SessionWriter::sampleFeltMassWith(std::unique_ptr<Engine> engine) {
  felt_engine_ = std::move(engine);
  felt_q_ = Eigen::VectorXd::Zero(n_);
  felt_qd_ = Eigen::VectorXd::Zero(n_);
}

void SessionWriter::sampleFeltMass(const NodeRecord& r) {
  if (!felt_engine_ || r.twin_step % SessionSummary::kFeltMassSampleSteps != 0) return;
  for (int i = 0; i < n_; ++i) felt_q_[i] = r.q[static_cast<std::size_t>(i)];
  try {
    felt_engine_->setState(r.twin_time_s, felt_q_, felt_qd_);
    felt_range_.add(calcFeltMass(*felt_engine_));
  } catch (const std::exception&) {
    // A recorded q the engine refuses (outside the limits by rounding): no sample.
  }
}

void SessionWriter::start() {
  thread_ = std::thread([this] { run(); });
}

void SessionWriter::run() {
  NodeRecord r;
  for (;;) {
    bool any = false;
    while (ring_.pop(r)) {
      any = true;
      writeRecord(r);
      sampleFeltMass(r);
      // The wrench log row: the step starting at (k - 1) dt received this wrench. Times are
      // multiples of dt, so a replay at the same dt meets every sample exactly.
      const double t = static_cast<double>(r.twin_step - 1) * dt_;
      auto res = std::to_chars(buf_, buf_ + sizeof(buf_), t);
      log_.write(buf_, res.ptr - buf_);
      for (double v : r.wrench_F_H) {
        log_ << ',';
        res = std::to_chars(buf_, buf_ + sizeof(buf_), v);
        log_.write(buf_, res.ptr - buf_);
      }
      log_ << '\n';
      written_.fetch_add(1, std::memory_order_relaxed);
    }
    if (!any) {
      if (stop_.load(std::memory_order_acquire) && ring_.size() == 0) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
}

void SessionWriter::writeRecord(const NodeRecord& r) {
  auto put = [this](double v) {
    const auto res = std::to_chars(buf_, buf_ + sizeof(buf_), v);
    csv_.write(buf_, res.ptr - buf_);
  };
  auto sep = [this] { csv_ << ','; };
  put(r.twin_time_s);
  for (int i = 0; i < n_; ++i) sep(), put(r.q[static_cast<std::size_t>(i)]);
  for (int i = 0; i < n_; ++i) sep(), put(r.qd[static_cast<std::size_t>(i)]);
  for (int i = 0; i < n_; ++i) sep(), put(r.limit[static_cast<std::size_t>(i)]);
  if (with_contact_) {
    sep(), put(static_cast<double>(r.contact_count));
    sep(), put(r.contact_max_penetration_m);
    sep(), put(r.contact_normal_force_N);
  }
  for (double v : r.X_RE) sep(), put(v);
  for (double v : r.X_HF_setpoint) sep(), put(v);
  for (double v : r.wrench_F_H) sep(), put(v);
  sep(), put(r.step_status);
  for (double v : r.X_HF_actual) sep(), put(v);
  sep(), put(r.wall_time_s);
  sep(), put(static_cast<double>(r.cycle));
  sep(), put(r.node_state);
  sep(), put(r.sensor_status);
  for (double v : r.X_HF_sent) sep(), put(v);
  for (double v : r.raw_F_H) sep(), put(v);
  csv_ << '\n';
}

void SessionWriter::stopThread() noexcept {
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

std::uint64_t SessionWriter::finish() {
  stopThread();
  // Whatever the thread has not seen (it was never started, or records came after it ended);
  // the loop has stopped, so this thread is now the only one touching the ring.
  if (ring_.size() > 0) run();
  finished_ = true;
  csv_.flush();
  log_.flush();
  const bool ok = csv_.good() && log_.good();
  csv_.close();
  log_.close();
  if (!ok) {
    std::remove(partial(csv_path_).c_str());
    std::remove(partial(log_path_).c_str());
    throw std::runtime_error("write error on " + partial(csv_path_) + " or " + partial(log_path_) +
                             " (disk full?)");
  }
  // The wrench log first, then the CSV; if the second rename fails the first is taken back, so
  // a session is published whole or not at all.
  if (std::rename(partial(log_path_).c_str(), log_path_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(partial(csv_path_).c_str());
    std::remove(partial(log_path_).c_str());
    throw std::runtime_error("cannot rename " + partial(log_path_) + " to " + log_path_ + ": " +
                             why);
  }
  if (std::rename(partial(csv_path_).c_str(), csv_path_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(log_path_.c_str());
    std::remove(partial(csv_path_).c_str());
    throw std::runtime_error("cannot rename " + partial(csv_path_) + " to " + csv_path_ + ": " +
                             why);
  }
  return written_.load();
}

void SessionWriter::abandon() noexcept {
  stopThread();
  finished_ = true;
  csv_.close();
  log_.close();
  std::remove(partial(csv_path_).c_str());
  std::remove(partial(log_path_).c_str());
}

}  // namespace haptictwin
