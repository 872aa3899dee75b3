// Files and jobs for the batch tests (test_batch, test_batch_outputs): a fresh directory per
// test, text files, the wrench log of the tour profile, a job, and a check of a failed job.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "batch_job.hpp"
#include "haptictwin/io/timed_csv.hpp"
#include "haptictwin/sim/scripted_wrench.hpp"
#include "test_support.hpp"

namespace haptictwin::test {

inline void writeText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

/// A wrench log: the tour profile for `seconds` at 1 kHz (what haptictwin-run --wrench-log
/// writes).
inline std::vector<TimedRow> tourLog(double seconds) {
  ScriptedWrench script;
  std::vector<TimedRow> rows;
  for (int k = 0; k < static_cast<int>(std::lround(seconds / 1e-3)); ++k) {
    TimedRow r;
    r.time_s = static_cast<double>(k) * 1e-3;
    const Vector6d w = script.calcWrench_F_H(r.time_s);
    for (int i = 0; i < 6; ++i) r.values[static_cast<size_t>(i)] = w[i];
    rows.push_back(r);
  }
  return rows;
}

/// A wrench-log job "test [name]" writing <dir>/<name>.csv.
inline app::BatchJob wrenchJob(const std::string& dir, const std::string& name,
                               const std::string& input) {
  app::BatchJob j;
  j.name = name;
  j.where = "test [" + name + "]";
  j.input = input;
  j.output = dir + "/" + name + ".csv";
  return j;
}

/// Runs the job, expects it to fail with every one of `needles` in its error, leaving no output.
inline void expectFailure(const app::BatchJob& job, const std::vector<std::string>& needles) {
  const app::JobResult r = app::runBatchJob(job, nullptr);
  EXPECT_FALSE(r.ok);
  for (const std::string& n : needles) {
    EXPECT_NE(r.error.find(n), std::string::npos) << "'" << n << "' not in: " << r.error;
  }
  EXPECT_FALSE(std::filesystem::exists(job.output)) << "a failed job left " << job.output;
}

}  // namespace haptictwin::test
