// Every chain of ../shared/urdf-corpus/MANIFEST.tsv loads with its base, tip and number of
// movable joints; the row marked `error` is rejected with a clear message, not a crash.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "haptictwin/errors.hpp"
#include "haptictwin/model/urdf_loader.hpp"
#include "test_support.hpp"

namespace haptictwin {
namespace {

struct Row {
  std::string file, base, tip, expect;
  int dof = 0;
};

std::vector<Row> readManifest(const std::string& path) {
  std::ifstream in(path);
  std::vector<Row> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::istringstream fields(line);
    Row r;
    std::string dof;
    std::getline(fields, r.file, '\t');
    std::getline(fields, r.base, '\t');
    std::getline(fields, r.tip, '\t');
    std::getline(fields, dof, '\t');
    std::getline(fields, r.expect, '\t');
    r.dof = std::stoi(dof);
    rows.push_back(r);
  }
  return rows;
}

TEST(UrdfCorpus, EveryManifestRowLoadsOrFailsAsListed) {
  const std::string shared = test::sharedDir();
  if (shared.empty()) GTEST_SKIP() << "../shared is not present";
  const std::vector<Row> rows = readManifest(shared + "/urdf-corpus/MANIFEST.tsv");
  ASSERT_GE(rows.size(), 9u);
  int errors = 0;
  for (const Row& r : rows) {
    SCOPED_TRACE(r.file);
    const std::string path = shared + "/urdf-corpus/" + r.file;
    if (r.expect == "ok") {
      const RobotModel m = loadRobotModel(path, {r.base, r.tip, 1.0});
      EXPECT_EQ(m.getNumJoints(), r.dof);
      EXPECT_EQ(m.getBaseLink(), r.base);
      EXPECT_EQ(m.getTipLink(), r.tip);
    } else {
      ASSERT_EQ(r.expect, "error");
      ++errors;
      try {
        loadRobotModel(path, {r.base, r.tip, 1.0});
        ADD_FAILURE() << "expected a ModelError";
      } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find(r.file), std::string::npos) << e.what();
      }
    }
  }
  EXPECT_EQ(errors, 1);
}

}  // namespace
}  // namespace haptictwin
