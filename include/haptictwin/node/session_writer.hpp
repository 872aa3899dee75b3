// Writes a live node session while it runs: a writer thread drains the loop's SpscRing into
//  - the trajectory CSV of the batch tool (docs/csv-schema.md, with the HF_actual columns) plus
//    the node's own columns appended (docs/node.md), and
//  - a wrench log (docs/batch.md) of exactly what the twin received, step by step, so that
//    `haptictwin-batch --input <stem>.wrench.csv` replays the session.
// Both go to "<path>.partial" files that are renamed into place by finish(); a failed session
// leaves no half-written output under the final names.
#pragma once

#include <atomic>
#include <cstdint>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "haptictwin/felt_mass.hpp"
#include "haptictwin/node/node_record.hpp"
#include "haptictwin/node/spsc_ring.hpp"
#include "haptictwin/twin.hpp"

namespace haptictwin {

class SessionWriter {
 public:
  /// Opens both partial files and writes the headers and the initial row (the twin's state
  /// now, zero wrench). dt_s is the twin's step (s). `with_contact` (a twin with a
  /// ContactModel): the CSV has the contact columns after the limit columns, as the batch
  /// tool's (TrajectoryRecorder). Throws std::runtime_error naming a file that cannot be created.
  SessionWriter(const Twin& twin, const std::string& csv_path, const std::string& wrench_log_path,
                double dt_s, std::size_t ring_capacity, bool with_contact = false);
  ~SessionWriter();
  SessionWriter(const SessionWriter&) = delete;
  SessionWriter& operator=(const SessionWriter&) = delete;

  SpscRing<NodeRecord>& getRing() { return ring_; }

  /// Before start(): the writer thread also samples the felt mass (felt_mass.hpp) at the
  /// recorded q of every SessionSummary::kFeltMassSampleSteps-th twin step on `engine`, its own
  /// engine of the twin's model and parameters, so that the loop never computes a mass matrix.
  void sampleFeltMassWith(std::unique_ptr<Engine> engine);
  /// The samples taken; read after finish().
  const FeltMassRange& getFeltMassRange() const { return felt_range_; }

  /// Starts the writer thread.
  void start();
  /// Drains the ring, stops the thread, closes and renames both files. Returns the number of
  /// twin steps written. Throws std::runtime_error on a write error (both partial files are
  /// then removed).
  std::uint64_t finish();
  /// Stops and removes the partial files without publishing them.
  void abandon() noexcept;

  std::uint64_t getNumWritten() const { return written_.load(); }

  /// The node's columns appended after the trajectory CSV's (docs/node.md).
  static const std::vector<std::string>& nodeColumns();

 private:
  void run();
  void writeRecord(const NodeRecord& r);
  void sampleFeltMass(const NodeRecord& r);
  void stopThread() noexcept;

  int n_;
  bool with_contact_;
  double dt_;
  std::string csv_path_, log_path_;
  std::ofstream csv_, log_;
  SpscRing<NodeRecord> ring_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> written_{0};
  bool finished_ = false;
  char buf_[64];
  std::unique_ptr<Engine> felt_engine_;
  Eigen::VectorXd felt_q_, felt_qd_;
  FeltMassRange felt_range_;
};

}  // namespace haptictwin
