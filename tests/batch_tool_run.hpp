// Runs the haptictwin-batch binary (HAPTICTWIN_BATCH) in a directory, for the tests of its
// reports, merges and --skip-done: what a user types, its exit code, stdout and stderr.
#pragma once

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "batch_test_files.hpp"
#include "haptictwin/io/json.hpp"
#include "test_support.hpp"

namespace haptictwin::test {

struct ToolRun {
  int exit_code = -1;
  std::string out, err;
};

/// `haptictwin-batch args...` with `dir` as its working directory (args hold no single quote).
inline ToolRun runBatchTool(const std::string& dir, const std::vector<std::string>& args) {
  std::string cmd = "cd '" + dir + "' && '" HAPTICTWIN_BATCH "'";
  for (const std::string& a : args) cmd += " '" + a + "'";
  const std::string out = dir + "/.tool-stdout", err = dir + "/.tool-stderr";
  cmd += " >'" + out + "' 2>'" + err + "' </dev/null";
  const int status = std::system(cmd.c_str());
  ToolRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readFile(out);
  r.err = readFile(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

/// A wrench log of `rows` samples at 1 kHz of a constant push `fx` (N): 0.01 s by default.
inline void writeTinyLog(const std::string& path, double fx = 1.0, int rows = 10) {
  std::string text = "time_s,f_F_H_x,f_F_H_y,f_F_H_z,m_F_H_x,m_F_H_y,m_F_H_z\n";
  for (int k = 0; k < rows; ++k) {
    text += std::to_string(k * 1e-3) + "," + std::to_string(fx) + ",0,0,0,0,0\n";
  }
  writeText(path, text);
}

/// `[jI]` sections, j0 to j<count-1>, alternately on the SCARA and the Panda, replaying `input`
/// (one per job from `inputs` when given) into out/jI.csv.
inline std::string tinyManifest(int count, const std::vector<std::string>& inputs = {"log.csv"}) {
  std::string text;
  for (int i = 0; i < count; ++i) {
    const std::string n = std::to_string(i);
    text += "[j" + n + "]\nmodel = " + (i % 2 ? "panda" : "scara") +
            "\ninput = " + inputs[static_cast<std::size_t>(i) % inputs.size()] +
            "\noutput = out/j" + n + ".csv\n\n";
  }
  return text;
}

inline Json readJson(const std::string& path) {
  return Json::parse(readFile(path));
}

/// The identity of a file as published: inode, mtime (ns) and bytes.
struct FileState {
  ino_t inode = 0;
  long long mtime_ns = 0;
  std::string bytes;
  bool operator==(const FileState& o) const {
    return inode == o.inode && mtime_ns == o.mtime_ns && bytes == o.bytes;
  }
};

inline FileState fileState(const std::string& path) {
  struct stat st {};
  EXPECT_EQ(::stat(path.c_str(), &st), 0) << path;
  return {st.st_ino, st.st_mtim.tv_sec * 1000000000LL + st.st_mtim.tv_nsec, readFile(path)};
}

}  // namespace haptictwin::test
