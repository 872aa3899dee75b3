// Contact everywhere a twin runs (docs/contact.md, issue 20), through the binaries as a user runs
// them: the contact options in --help with their units, the refusals (a contact option without a
// scene, the reference engine with a scene, a link that is not the twin's, a missing scene file),
// haptictwin-run's contact columns and summary, the unchanged CSV without a scene, a batch sweep
// over two scenes and --skip-done re-running a job whose scene file changed.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "batch_tool_run.hpp"
#include "haptictwin/io/json.hpp"
#include "haptictwin/io/trajectory_recorder.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/util/sha256.hpp"
#include "test_support.hpp"

namespace haptictwin {
namespace {

namespace fs = std::filesystem;

struct Ran {  // as test::ToolRun, for any tool
  int exit_code = -1;
  std::string out, err;
};

// `tool args...` in `dir` (args hold no single quote).
Ran runIn(const std::string& dir, const std::string& tool, const std::vector<std::string>& args) {
  std::string cmd = "cd '" + dir + "' && '" + tool + "'";
  for (const std::string& a : args) cmd += " '" + a + "'";
  const std::string out = dir + "/.stdout", err = dir + "/.stderr";
  cmd += " >'" + out + "' 2>'" + err + "' </dev/null";
  const int status = std::system(cmd.c_str());
  Ran r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = test::readFile(out);
  r.err = test::readFile(err);
  return r;
}

std::string firstLine(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

std::vector<std::string> splitComma(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cell);
      cell.clear();
    } else {
      cell += c;
    }
  }
  out.push_back(cell);
  return out;
}

// A table box of `height_m` (m) thick whose top is at z = top_m in R, in front of the Panda.
std::string tableScene(double top_m, double height_m = 0.05) {
  return "<?xml version=\"1.0\"?>\n<robot name=\"cell\">\n  <link name=\"cell\"/>\n"
         "  <link name=\"table\">\n    <collision>\n      <geometry><box size=\"1 0.6 " +
         std::to_string(height_m) +
         "\"/></geometry>\n    </collision>\n  </link>\n"
         "  <joint name=\"cell_to_table\" type=\"fixed\">\n    <parent link=\"cell\"/>\n"
         "    <child link=\"table\"/>\n    <origin xyz=\"0.65 0 " +
         std::to_string(top_m - height_m / 2) + "\"/>\n  </joint>\n</robot>\n";
}

// A closed ASCII STL cube of edge `edge_m` (m) centred at the origin, 12 outward triangles.
std::string cubeStl(double edge_m) {
  const double h = edge_m / 2;
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  auto corner = [h](int i) {
    return std::to_string((i & 1) ? h : -h) + " " + std::to_string((i & 2) ? h : -h) + " " +
           std::to_string((i & 4) ? h : -h);
  };
  std::string stl = "solid cube\n";
  for (const auto& q : quads) {
    const int tris[2][3] = {{q[0], q[1], q[2]}, {q[0], q[2], q[3]}};
    for (const auto& t : tris) {
      stl += "facet normal 0 0 0\nouter loop\n";
      for (const int v : t) stl += "vertex " + corner(v) + "\n";
      stl += "endloop\nendfacet\n";
    }
  }
  return stl + "endsolid cube\n";
}

// A scene of one mesh obstacle, `file`, its centre at z = 0.1 m in front of the Panda.
std::string meshScene(const std::string& file) {
  return "<?xml version=\"1.0\"?>\n<robot name=\"cell\">\n  <link name=\"cell\"/>\n"
         "  <link name=\"block\">\n    <collision>\n      <geometry><mesh filename=\"" +
         file +
         "\"/></geometry>\n    </collision>\n  </link>\n"
         "  <joint name=\"cell_to_block\" type=\"fixed\">\n    <parent link=\"cell\"/>\n"
         "    <child link=\"block\"/>\n    <origin xyz=\"0.65 0 0.1\"/>\n  </joint>\n</robot>\n";
}

class ContactApps : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::tempDir("contact-apps");
    test::writeText(path("table.urdf"), tableScene(0.2));
  }
  std::string path(const std::string& name) const { return dir_ + "/" + name; }
  Ran run(std::vector<std::string> args) { return runIn(dir_, HAPTICTWIN_RUN, args); }
  Ran batch(std::vector<std::string> args) { return runIn(dir_, HAPTICTWIN_BATCH, args); }
  std::string dir_;
};

TEST_F(ContactApps, HelpListsTheContactOptionsWithTheirUnits) {
  const Ran r = run({"--help"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* option :
       {"--scene", "--contact-links", "--contact-stiffness", "--contact-dissipation",
        "--contact-mu-static", "--contact-mu-dynamic", "--contact-mu-viscous",
        "--contact-transition-velocity", "--contact-mesh-resolution", "--self-collision"}) {
    EXPECT_NE(r.out.find(option), std::string::npos) << option << "\n" << r.out;
  }
  // Each unit in its option's entry (up to the next option: Boost wraps the help text).
  auto lineOf = [&](const std::string& option) {
    const std::size_t at = r.out.find(option + " ");
    if (at == std::string::npos) return std::string();
    return r.out.substr(at, r.out.find("\n  --", at) - at);
  };
  EXPECT_NE(lineOf("--contact-stiffness").find("N/m^3"), std::string::npos) << r.out;
  EXPECT_NE(lineOf("--contact-dissipation").find("s/m"), std::string::npos) << r.out;
  EXPECT_NE(lineOf("--contact-transition-velocity").find("m/s"), std::string::npos) << r.out;
  EXPECT_NE(lineOf("--contact-mesh-resolution").find("(m"), std::string::npos) << r.out;
  // The defaults are ContactParameters' own.
  EXPECT_NE(lineOf("--contact-stiffness").find(shortestText(ContactParameters{}.stiffness_Npm3)),
            std::string::npos)
      << r.out;
}

TEST_F(ContactApps, ContactOptionWithoutASceneIsRefusedNamingIt) {
  const Ran r = run({"--contact-stiffness", "1e6", "--duration", "0.01", "-o", "a.csv"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--contact-stiffness needs --scene FILE"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("a.csv")));
  // Self-collision needs no scene: the same option is then accepted.
  const Ran self = run({"--self-collision", "--contact-stiffness", "1e6", "--duration", "0.01",
                        "-o", "b.csv", "--plot", "false"});
  EXPECT_EQ(self.err.find("needs --scene"), std::string::npos) << self.err;
}

// Given is what counts, not the value: a contact option typed with its default value (2e7 is
// ContactParameters' stiffness) is refused without a scene like any other, on the command line
// and as a manifest key; without it (nothing given) the same run and job are accepted.
TEST_F(ContactApps, ContactOptionGivenWithItsDefaultWithoutASceneIsRefused) {
  const std::string k = shortestText(ContactParameters{}.stiffness_Npm3);
  const Ran r = run({"--contact-stiffness", k, "--duration", "0.01", "-o", "a.csv"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--contact-stiffness needs --scene FILE"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("a.csv")));
  const Ran free = run({"--duration", "0.01", "-o", "b.csv", "--plot", "false"});
  EXPECT_EQ(free.exit_code, 0) << free.err;
  test::writeTinyLog(path("log.csv"));
  test::writeText(path("jobs.ini"),
                  "[a]\nmodel = panda\ninput = log.csv\noutput = out/a.csv\n"
                  "contact-stiffness = " +
                      k +
                      "\n\n[b]\nmodel = panda\n"
                      "input = log.csv\noutput = out/b.csv\n");
  const Ran b = batch({"--manifest", "jobs.ini"});
  EXPECT_NE(b.exit_code, 0) << b.out;
  EXPECT_NE((b.err + b.out).find("contact-stiffness needs scene FILE"), std::string::npos)
      << b.err << b.out;
  EXPECT_FALSE(fs::exists(path("out/a.csv")));
  EXPECT_TRUE(fs::exists(path("out/b.csv"))) << b.err << b.out;
}

// The contact's dt refusal names the option as the user gives it: "--contact-..." on the command
// line, the manifest's key "contact-..." in a batch job (as the damping's refusal does).
TEST_F(ContactApps, ContactTimeStepRefusalNamesTheManifestKey) {
  // 1e10 N/m^3: the stiffness' bound (the only one of the defaults' contact) falls below 1 ms.
  const Ran r = run({"--scene", "table.urdf", "--contact-stiffness", "1e10", "--duration", "0.01",
                     "-o", "a.csv"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("lower --contact-stiffness (now 1e+10)"), std::string::npos) << r.err;
  test::writeTinyLog(path("log.csv"));
  test::writeText(path("jobs.ini"),
                  "[a]\nmodel = panda\nscene = table.urdf\ncontact-stiffness = 1e10\n"
                  "input = log.csv\noutput = out/a.csv\n");
  const Ran b = batch({"--manifest", "jobs.ini"});
  const std::string said = b.err + b.out;
  EXPECT_NE(b.exit_code, 0) << said;
  EXPECT_NE(said.find("lower contact-stiffness (now 1e+10)"), std::string::npos) << said;
  EXPECT_EQ(said.find("--contact-"), std::string::npos) << said;
}

TEST_F(ContactApps, ReferenceEngineWithASceneIsRefused) {
  const Ran r =
      run({"--scene", "table.urdf", "--engine", "reference", "--duration", "0.01", "-o", "a.csv"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("use --engine simbody"), std::string::npos) << r.err;
}

TEST_F(ContactApps, UnknownContactLinkNamesTheClosest) {
  const Ran r = run({"--scene", "table.urdf", "--contact-links", "panda_lnk7", "--duration", "0.01",
                     "-o", "a.csv"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("panda_lnk7"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("panda_link7"), std::string::npos) << r.err;
}

TEST_F(ContactApps, MissingSceneFileNamesThePath) {
  const Ran r = run({"--scene", "no/such/cell.urdf", "--duration", "0.01", "-o", "a.csv"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no/such/cell.urdf"), std::string::npos) << r.err;
}

TEST_F(ContactApps, RunWithASceneWritesTheContactColumnsAndSummary) {
  const Ran r =
      run({"--scene", "table.urdf", "--duration", "0.05", "-o", "with.csv", "--plot", "false"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> cols = splitComma(firstLine(path("with.csv")));
  // After the limit columns, before the pose of E.
  const auto limit_end = std::find(cols.begin(), cols.end(), "p_RE_x");
  ASSERT_NE(limit_end, cols.end());
  ASSERT_GE(limit_end - cols.begin(), 3);
  EXPECT_EQ(*(limit_end - 3), "contact_count");
  EXPECT_EQ(*(limit_end - 2), "contact_max_penetration_m");
  EXPECT_EQ(*(limit_end - 1), "contact_normal_force_N");
  EXPECT_EQ((limit_end - 4)->rfind("limit_", 0), 0u) << *(limit_end - 4);
  const Json summary = test::readJson(path("with.json"));
  ASSERT_TRUE(summary.contains("contact")) << summary.dump();
  const Json& c = summary["contact"];
  EXPECT_EQ(c["scene_file"], "table.urdf");
  EXPECT_EQ(c["scene_sha256"], sha256HexOfFile(path("table.urdf")));
  EXPECT_EQ(c["parameters"]["stiffness_Npm3"], ContactParameters{}.stiffness_Npm3);
  for (const char* key :
       {"steps_in_contact", "max_penetration_m", "max_normal_force_N", "first_contact_s"}) {
    EXPECT_TRUE(c.contains(key)) << key;
  }
  EXPECT_NE(r.out.find("contact    "), std::string::npos) << r.out;  // the printed line
}

TEST_F(ContactApps, WithoutASceneTheCsvIsAsBefore) {
  const Ran r = run({"--duration", "0.05", "-o", "free.csv", "--plot", "false"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The old layout: a recorder built as before this change (no contact columns).
  const auto model = std::make_shared<const RobotModel>(loadRobotModelFromString(
      getBuiltinModel("panda").urdf, "builtin:panda", getBuiltinModel("panda").chain));
  const std::vector<std::string> old_columns = TrajectoryRecorder(*model, 0).getColumnNames();
  EXPECT_EQ(splitComma(firstLine(path("free.csv"))), old_columns);
  EXPECT_FALSE(test::readJson(path("free.json")).contains("contact"));
}

TEST_F(ContactApps, BatchSweepsOverTwoScenes) {
  test::writeTinyLog(path("log.csv"));
  test::writeText(path("low.urdf"), tableScene(0.1));
  test::writeText(path("jobs.ini"),
                  "[sweep cells]\nvary scene = table.urdf | low.urdf\nmodel = panda\n"
                  "input = log.csv\nname = {scene.stem}\noutput = out/{scene.stem}.csv\n");
  const Ran r = batch({"--manifest", "jobs.ini"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  for (const char* stem : {"table", "low"}) {
    const std::string csv = path(std::string("out/") + stem + ".csv");
    EXPECT_NE(firstLine(csv).find("contact_normal_force_N"), std::string::npos) << csv;
    const Json sidecar = test::readJson(path(std::string("out/") + stem + ".json"));
    EXPECT_EQ(sidecar["scene_file"], std::string(stem) + ".urdf");
    EXPECT_EQ(sidecar["scene_sha256"], sha256HexOfFile(path(std::string(stem) + ".urdf")));
    EXPECT_TRUE(sidecar["parameters"].contains("contact")) << sidecar.dump();
    EXPECT_TRUE(sidecar["summary"].contains("contact")) << sidecar.dump();
  }
}

TEST_F(ContactApps, SkipDoneRerunsAJobWhenItsSceneChanges) {
  test::writeTinyLog(path("log.csv"));
  test::writeText(path("jobs.ini"),
                  "[a]\nmodel = panda\nscene = table.urdf\ninput = log.csv\noutput = out/a.csv\n"
                  "\n[b]\nmodel = panda\ninput = log.csv\noutput = out/b.csv\n");
  ASSERT_EQ(batch({"--manifest", "jobs.ini"}).exit_code, 0);
  const Ran same = batch({"--manifest", "jobs.ini", "--skip-done"});
  ASSERT_EQ(same.exit_code, 0) << same.err;
  EXPECT_EQ(same.err.find("re-running"), std::string::npos) << same.err;

  test::writeText(path("table.urdf"), tableScene(0.25));  // the same path, another table
  const Ran changed = batch({"--manifest", "jobs.ini", "--skip-done"});
  ASSERT_EQ(changed.exit_code, 0) << changed.err;
  EXPECT_NE(changed.err.find("[a]: re-running: its scene table.urdf changed since"),
            std::string::npos)
      << changed.err;
  EXPECT_EQ(changed.err.find("[b]: re-running"), std::string::npos) << changed.err;

  // A changed contact option is a different job too.
  std::string text = test::readFile(path("jobs.ini"));
  text.replace(text.find("scene = table.urdf\n"), 19,
               "scene = table.urdf\ncontact-stiffness = 1e7\n");
  test::writeText(path("jobs.ini"), text);
  const Ran option = batch({"--manifest", "jobs.ini", "--skip-done"});
  ASSERT_EQ(option.exit_code, 0) << option.err;
  EXPECT_NE(option.err.find("[a]: re-running: its sidecar records no contact-stiffness"),
            std::string::npos)
      << option.err;
}

// The meshes change results, so a job whose collision mesh changed (the scene file itself the
// same) runs again; the sidecar records each mesh's sha256.
TEST_F(ContactApps, SkipDoneRerunsAJobWhenACollisionMeshChanges) {
  test::writeTinyLog(path("log.csv"));
  test::writeText(path("block.stl"), cubeStl(0.1));
  test::writeText(path("block.urdf"), meshScene("block.stl"));
  test::writeText(path("jobs.ini"),
                  "[a]\nmodel = panda\nscene = block.urdf\ninput = log.csv\noutput = out/a.csv\n");
  ASSERT_EQ(batch({"--manifest", "jobs.ini"}).exit_code, 0);
  const Json sidecar = test::readJson(path("out/a.json"));
  ASSERT_TRUE(sidecar.contains("contact_mesh_sha256")) << sidecar.dump();
  EXPECT_EQ(sidecar["contact_mesh_sha256"].size(), 1u) << sidecar.dump();
  const Ran same = batch({"--manifest", "jobs.ini", "--skip-done"});
  ASSERT_EQ(same.exit_code, 0) << same.err;
  EXPECT_EQ(same.err.find("re-running"), std::string::npos) << same.err;

  test::writeText(path("block.stl"), cubeStl(0.12));  // the same scene file, a larger block
  const Ran changed = batch({"--manifest", "jobs.ini", "--skip-done"});
  ASSERT_EQ(changed.exit_code, 0) << changed.err;
  EXPECT_NE(changed.err.find("[a]: re-running: its collision mesh"), std::string::npos)
      << changed.err;
  EXPECT_NE(changed.err.find("block.stl changed since"), std::string::npos) << changed.err;
}

// Shapes on the fixed base share the scene's clique: a twin without collision geometry on a
// moving link would pass through every obstacle, so it is refused, not run.
TEST_F(ContactApps, SceneWithNothingOfTheTwinThatMovesIsRefused) {
  const Ran r = run({"--scene", "table.urdf", "--contact-links", "panda_link0", "--duration",
                     "0.01", "-o", "a.csv"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no link of the twin that moves has <collision> geometry among "
                       "--contact-links panda_link0"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(path("a.csv")));
}

}  // namespace
}  // namespace haptictwin
