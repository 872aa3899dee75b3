// [sweep NAME] sections of the batch manifest (docs/batch.md, "Sweeps"): the product of the vary
// lines in order, names and outputs from the templates, robot sections and built-in models,
// globs, the equality of an expanded job with the same [job], deterministic shards, and each
// refusal naming the manifest line (and the item or placeholder).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "batch_manifest.hpp"
#include "manifest_text.hpp"
#include "sweep_template.hpp"

namespace haptictwin {
namespace {

namespace fs = std::filesystem;
using app::BatchJob;

using test::manifestError;
using test::readManifestText;

#define EXPECT_CONTAINS(text, needle) \
  EXPECT_NE(std::string(text).find(needle), std::string::npos) << (text)

std::vector<std::string> names(const std::vector<BatchJob>& jobs) {
  std::vector<std::string> out;
  for (const BatchJob& j : jobs) out.push_back(j.name);
  return out;
}

const char* const kReplays =
    "[sweep replays]\n"                                            // 1
    "vary robot = panda | scara | ur16e-tool\n"                    // 2
    "vary scale = 0.5 | 1\n"                                       // 3
    "input = logs/take.1.csv\n"                                    // 4
    "name = {sweep}-{robot}-{scale}-{robot.index}{scale.index}\n"  // 5
    "output = out/{robot}/{scale}/{input.stem}.csv\n"              // 6
    "d-cart-p = 25\n"                                              // 7
    "\n"                                                           // 8
    "[robot ur16e-tool]\n"                                         // 9
    "urdf = models/ur16e.urdf\n"                                   // 10
    "base = base_link\n"                                           // 11
    "tip = tool0\n"                                                // 12
    "q0 = 0, -1.2, 1.4, 0, 0.9, 0\n";                              // 13

TEST(BatchSweep, TheProductInOrderTheLastVaryLineFastest) {
  const std::vector<BatchJob> jobs = readManifestText(kReplays);
  EXPECT_EQ(names(jobs),
            (std::vector<std::string>{"replays-panda-0.5-00", "replays-panda-1-01",
                                      "replays-scara-0.5-10", "replays-scara-1-11",
                                      "replays-ur16e-tool-0.5-20", "replays-ur16e-tool-1-21"}));
  ASSERT_EQ(jobs.size(), 6u);
  EXPECT_EQ(jobs[0].output, "out/panda/0.5/take.1.csv");
  EXPECT_EQ(jobs[5].output, "out/ur16e-tool/1/take.1.csv");
  EXPECT_EQ(jobs[2].twin.model.builtin, "scara");
  EXPECT_EQ(jobs[2].twin.model.scale, 0.5);
  EXPECT_EQ(jobs[3].twin.model.scale, 1.0);
  EXPECT_EQ(jobs[4].twin.model.urdf, "models/ur16e.urdf");
  EXPECT_EQ(jobs[4].twin.model.tip, "tool0");
  EXPECT_EQ(jobs[1].twin.params.d_cart_p_Nspm, 25.0);
  EXPECT_EQ(jobs[1].where, "jobs.ini:1 [sweep replays: replays-panda-1-01]");
  // The robot's keys are the job's settings, as if written in a [job].
  EXPECT_EQ(jobs[4].settings,
            (std::map<std::string, std::string>{{"urdf", "models/ur16e.urdf"},
                                                {"base", "base_link"},
                                                {"tip", "tool0"},
                                                {"q0", "0, -1.2, 1.4, 0, 0.9, 0"},
                                                {"scale", "0.5"},
                                                {"input", "logs/take.1.csv"},
                                                {"output", "out/ur16e-tool/0.5/take.1.csv"},
                                                {"d-cart-p", "25"}}));
  EXPECT_EQ(jobs[0].settings.at("model"), "panda");
}

TEST(BatchSweep, TheShippedExampleIsSixJobsOfThreeRobotsAtTwoScales) {
  const std::vector<BatchJob> jobs =
      app::readManifest(std::string(HAPTICTWIN_SOURCE_DIR) + "/examples/sweep.ini");
  EXPECT_EQ(names(jobs),
            (std::vector<std::string>{"panda-x0.5", "panda-x1", "scara-x0.5", "scara-x1",
                                      "ur16e-tool-x0.5", "ur16e-tool-x1"}));
  ASSERT_EQ(jobs.size(), 6u);
  EXPECT_EQ(jobs[5].output, "out/sweep/ur16e-tool/session_wrench-x1.csv");
  EXPECT_EQ(jobs[5].twin.model.urdf, "models/ur16e.urdf");
}

TEST(BatchSweep, BracesStemsAndTheDefaultName) {
  const std::vector<BatchJob> jobs = readManifestText(
      "[sweep s]\nvary input = a/b.c/take | x.y.csv\nvary dt = 0.001 | 0.002\n"
      "output = o/{{{input.stem}}}-{dt.index}}}.csv\n");
  ASSERT_EQ(jobs.size(), 4u);
  EXPECT_EQ(jobs[0].output, "o/{take}-0}.csv");
  EXPECT_EQ(jobs[3].output, "o/{x.y}-1}.csv");
  EXPECT_EQ(jobs[3].name, "o/{x.y}-1}.csv");  // no name template: the output
  EXPECT_EQ(jobs[3].dt_s, 0.002);
  EXPECT_EQ(app::pathStem("dir/.hidden"), ".hidden");
  EXPECT_EQ(app::pathStem("dir.d/noext"), "noext");
  // {output} in the name template.
  EXPECT_EQ(
      readManifestText("[sweep s]\ninput = a.csv\nvary scale = 1 | 2\nname = n-{output.stem}\n"
                       "output = o/{scale}.csv\n")[1]
          .name,
      "n-2");
}

TEST(BatchSweep, AGlobExpandsToTheRegularFilesItMatchesSorted) {
  const fs::path dir =
      fs::temp_directory_path() / ("haptictwin-sweep-glob-" + std::to_string(::getpid()));
  fs::create_directories(dir / "d.csv");  // a directory: not matched
  for (const char* f : {"c.csv", "a.csv", "B.csv", "x.txt"}) std::ofstream(dir / f) << "x";
  const std::string d = dir.string();
  const std::vector<BatchJob> jobs =
      readManifestText("[sweep s]\nvary input = " + d + "/*.csv | " + d +
                       "/x.txt\noutput = o/{input.index}-{input.stem}.csv\n");
  // Matches count as items, bounded by the job bound (here 2) before any job is built.
  EXPECT_CONTAINS(
      manifestError("[sweep s]\noutput = o{input.index}\nvary input = " + d + "/*.csv\n", 2),
      "jobs.ini:3 [sweep s] item 1: the pattern '" + d + "/*.csv' matches more than 2 files");
  EXPECT_CONTAINS(
      manifestError("[sweep s]\noutput = o{input.index}\nvary input = x.csv | " + d + "/*.csv\n",
                    3),
      "item 2: the pattern '" + d + "/*.csv' matches more than 2 files");
  EXPECT_CONTAINS(manifestError("[sweep s]\ninput = a.csv\noutput = o{scale}\nvary scale = 1 | 2 "
                                "| 3\n",
                                2),
                  "jobs.ini:4 [sweep s] item 3: vary scale has more than 2 items");
  fs::remove_all(dir);
  ASSERT_EQ(jobs.size(), 4u);
  EXPECT_EQ(jobs[0].input, d + "/B.csv");  // bytewise: 'B' < 'a'
  EXPECT_EQ(jobs[1].input, d + "/a.csv");
  EXPECT_EQ(jobs[2].input, d + "/c.csv");
  EXPECT_EQ(jobs[3].input, d + "/x.txt");
  EXPECT_EQ(jobs[3].output, "o/3-x.csv");
}

TEST(BatchSweep, JobsAndSweepsInFileOrderGiveTheIndices) {
  const std::vector<BatchJob> jobs = readManifestText(
      "[a]\ninput = a.csv\noutput = a.out\n"
      "[sweep s]\ninput = a.csv\nvary scale = 1 | 2\noutput = s{scale}.out\n"
      "[robot unused]\nmodel = scara\n"
      "[b]\ninput = a.csv\noutput = b.out\n");
  EXPECT_EQ(names(jobs), (std::vector<std::string>{"a", "s1.out", "s2.out", "b"}));
  EXPECT_EQ(jobs[3].where, "jobs.ini:10 [b]");
}

TEST(BatchSweep, AnExpandedJobEqualsTheSameJobWrittenAsAJobSection) {
  const std::vector<BatchJob> swept = readManifestText(
      "[sweep s]\nvary robot = arm | excavator\nvary d-cart-p = 10 | 20\nkind = target-path\n"
      "input = p.csv\nname = {robot}-{d-cart-p}\noutput = o/{robot}-{d-cart-p}.csv\n"
      "hand-stiffness = 200\nengine = reference\n"
      "[robot arm]\nurdf = models/ur16e.urdf\nbase = base_link\ntip = tool0\nclamp-initial = "
      "true\n");
  const std::vector<BatchJob> written = readManifestText(
      "[arm-20]\nurdf = models/ur16e.urdf\nbase = base_link\ntip = tool0\nclamp-initial = true\n"
      "d-cart-p = 20\nkind = target-path\ninput = p.csv\noutput = o/arm-20.csv\n"
      "hand-stiffness = 200\nengine = reference\n");
  ASSERT_EQ(swept.size(), 4u);
  ASSERT_EQ(written.size(), 1u);
  const BatchJob& a = swept[1];
  const BatchJob& b = written[0];
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.settings, b.settings);
  for (const app::OptionEntry<BatchJob>& e : app::batchJobTable()) {
    EXPECT_EQ(e.get(a), e.get(b)) << e.key;  // every parsed field, as its table reads it back
  }
  EXPECT_NE(app::findEntry(app::batchJobTable(), "d-cart-p")->get(swept[0]),
            app::findEntry(app::batchJobTable(), "d-cart-p")->get(b));  // the comparison can fail
}

TEST(BatchSweep, TheSameManifestGivesTheSameJobsAndShardsCoverEachOnce) {
  const std::string text = std::string(kReplays) +
                           "[sweep more]\ninput = x.csv\nvary dt = 0.001 | "
                           "0.0005 | 0.002\noutput = m{dt}.csv\n";
  const std::vector<BatchJob> first = readManifestText(text), second = readManifestText(text);
  ASSERT_EQ(first.size(), 9u);
  ASSERT_EQ(second.size(), first.size());
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(first[i].name, second[i].name);
    EXPECT_EQ(first[i].output, second[i].output);
    EXPECT_EQ(first[i].settings, second[i].settings);
    EXPECT_EQ(first[i].where, second[i].where);
  }
  for (unsigned n = 1; n <= 7; ++n) {
    std::vector<int> seen(first.size(), 0);
    for (unsigned i = 0; i < n; ++i) {
      for (std::size_t j : app::selectShard(first.size(), i, n)) ++seen.at(j);
    }
    EXPECT_EQ(seen, std::vector<int>(first.size(), 1)) << n << " shards";
  }
}

TEST(BatchSweep, VaryLinesAreCheckedAtReadTimeNamingTheLineAndTheItem) {
  const std::string head = "[sweep s]\ninput = a.csv\noutput = o{scale}.csv\n";  // lines 1-3
  EXPECT_CONTAINS(manifestError(head + "vary modle = panda | scara\n"),
                  "jobs.ini:4 [sweep s]: vary 'modle': unknown key; did you mean 'model'?");
  EXPECT_CONTAINS(manifestError(head + "vary name = a | b\n"),
                  "jobs.ini:4 [sweep s]: name cannot be varied: it is a template");
  EXPECT_CONTAINS(manifestError("[sweep s]\ninput = a.csv\nvary output = a | b\n"),
                  "jobs.ini:3 [sweep s]: output cannot be varied");
  EXPECT_CONTAINS(manifestError(head + "vary scale =\n"),
                  "jobs.ini:4 [sweep s]: vary scale has no items");
  EXPECT_CONTAINS(manifestError(head + "vary scale = 1 | | 2\n"),
                  "jobs.ini:4 [sweep s]: item 2 of vary scale is empty");
  EXPECT_CONTAINS(manifestError(head + "vary scale = 1 |\n"),
                  "jobs.ini:4 [sweep s]: item 2 of vary scale is empty");
  EXPECT_CONTAINS(manifestError(head + "vary scale = 1 | -2\n"),
                  "jobs.ini:4 [sweep s] item 2: scale = -2: -2 is outside the accepted range");
  EXPECT_CONTAINS(manifestError(head + "vary kind = wrench-log | path\n"),
                  "jobs.ini:4 [sweep s] item 2: kind = path");
  EXPECT_CONTAINS(manifestError(head + "dt = fast\n"), "jobs.ini:4 [sweep s]: dt = fast");
  EXPECT_CONTAINS(manifestError(head + "speed = 3\n"), "jobs.ini:4 [sweep s]: unknown key 'speed'");
  EXPECT_CONTAINS(manifestError(head + "vary scale = 1 | 2\nvary scale = 3\n"),
                  "jobs.ini:5: 'scale' is already set at line 4 in jobs.ini:1 [sweep s]");
  EXPECT_CONTAINS(manifestError(head + "scale = 1\nvary scale = 2 | 3\n"),
                  "jobs.ini:5: 'scale' is already set at line 4 in jobs.ini:1 [sweep s]");
  EXPECT_CONTAINS(manifestError(head + "output = again.csv\n"),
                  "jobs.ini:4: 'output' is already set at line 3 in jobs.ini:1 [sweep s]");
  EXPECT_CONTAINS(manifestError(head + "vary input = logs/take #3.csv | b.csv\n"),
                  "jobs.ini:4 [sweep s]: 'vary input' = 'logs/take' is followed by a '#' after a "
                  "blank");
  EXPECT_CONTAINS(manifestError(head + "vary = 1 | 2\n"),
                  "jobs.ini:4 [sweep s]: 'vary' needs a key: vary KEY = a | b | c");
  EXPECT_CONTAINS(manifestError(head + "vary robot = panda | scara  # two\n"),
                  "jobs.ini:4 [sweep s]: 'vary robot' = 'panda | scara' is followed by a '#' after "
                  "a blank");
  EXPECT_CONTAINS(manifestError("vary scale = 1 | 2\n[sweep s]\n"),
                  "jobs.ini:1: key before the first [job] or [sweep NAME] section");
  EXPECT_CONTAINS(manifestError("[robot r]\nmodel = scara\n"),
                  "jobs.ini: the manifest has no [job] or [sweep NAME] section");
  EXPECT_CONTAINS(manifestError(head + "robot = panda\n"),
                  "jobs.ini:4 [sweep s]: 'robot' is given as vary robot = a | b");
}

TEST(BatchSweep, RobotsAreSectionsOrBuiltInsAndAloneChooseTheModel) {
  const std::string head = "[sweep s]\ninput = a.csv\noutput = o{robot}.csv\n";  // lines 1-3
  EXPECT_CONTAINS(manifestError(head + "vary robot = panda | pandaa\n"),
                  "jobs.ini:4 [sweep s] item 2: unknown robot 'pandaa': neither a [robot NAME] "
                  "section of the manifest (0 of them) nor a built-in model");
  EXPECT_CONTAINS(manifestError(head + "vary robot = panda | pandaa\n"), "did you mean 'panda'?");
  EXPECT_CONTAINS(manifestError(head + "vary robot = my-arn\n[robot my-arm]\nmodel = scara\n"),
                  "did you mean 'my-arm'?");
  EXPECT_CONTAINS(manifestError(head + "vary robot = r\n[robot r]\nmodel = scara\ninput = b.csv\n"),
                  "jobs.ini:7 [robot r]: 'input' is not a model key: a [robot NAME] section "
                  "takes only model, urdf, base, tip, scale, q0, clamp-initial");
  EXPECT_CONTAINS(manifestError(head + "vary robot = r\n[robot r]\nmodel = scarra\n"),
                  "jobs.ini:6 [robot r]: model = scarra");
  EXPECT_CONTAINS(manifestError(head + "vary robot = r\n[robot r]\nscale = 2\n"),
                  "jobs.ini:5 [robot r]: the robot section sets neither model nor urdf");
  EXPECT_CONTAINS(
      manifestError(head + "vary robot = r\n[robot r]\nmodel = scara\n[robot r]\nmodel = panda\n"),
      "jobs.ini:7 [robot r]: the robot name 'r' is already used by jobs.ini:5 [robot r]");
  EXPECT_CONTAINS(manifestError(head + "vary robot = panda\nurdf = x.urdf\n"),
                  "jobs.ini:5 [sweep s]: urdf (line 5) and vary robot (line 4) both choose the "
                  "model");
  EXPECT_CONTAINS(manifestError(head + "model = scara\nvary robot = panda | scara\n"),
                  "jobs.ini:5 [sweep s]: model (line 4) and vary robot (line 5) both choose the "
                  "model");
  EXPECT_CONTAINS(manifestError(head + "vary tip = a | b\nvary robot = panda\n"),
                  "tip (line 4) and vary robot (line 5)");
  EXPECT_CONTAINS(
      manifestError(head +
                    "vary robot = panda | r\nscale = 2\n[robot r]\nmodel = scara\nscale = 1\n"),
      "jobs.ini:4 [sweep s] item 2: robot 'r' sets scale (jobs.ini:8 [robot r]) and so "
      "does the sweep (line 5): set it in one place");
  // A robot section may be named as a built-in is: the section wins.
  const std::vector<BatchJob> jobs =
      readManifestText(head + "vary robot = panda\n[robot panda]\nmodel = scara\n");
  EXPECT_EQ(jobs.at(0).twin.model.builtin, "scara");
}

TEST(BatchSweep, TemplatesAreCheckedNamingTheLineAndThePlaceholder) {
  const std::string head = "[sweep s]\ninput = a.csv\nvary robot = panda | scara\n";  // 1-3
  EXPECT_CONTAINS(manifestError(head + "output = o/{robt}.csv\n"),
                  "jobs.ini:4 [sweep s]: output = 'o/{robt}.csv': unknown placeholder {robt}");
  EXPECT_CONTAINS(manifestError(head + "output = o/{robt}.csv\n"), "did you mean {robot}?");
  EXPECT_CONTAINS(manifestError(head + "output = o/{dt}-{robot}.csv\n"),
                  "unknown placeholder {dt}: this sweep does not set dt");
  EXPECT_CONTAINS(manifestError(head + "output = o/{input.index}-{robot}.csv\n"),
                  "unknown placeholder {input.index}: input is fixed in this sweep");
  EXPECT_CONTAINS(manifestError(head + "output = o/{output}-{robot}.csv\n"),
                  "unknown placeholder {output}: the templates cannot use output");
  EXPECT_CONTAINS(manifestError(head + "output = o/{robot.csv\n"),
                  "jobs.ini:4 [sweep s]: output = 'o/{robot.csv': the '{' at column 3 is not "
                  "closed by a '}'");
  EXPECT_CONTAINS(manifestError(head + "output = o/{robot}}.csv\n"),
                  "jobs.ini:4 [sweep s]: output = 'o/{robot}}.csv': a '}' at column 10 closes no "
                  "'{'");
  EXPECT_CONTAINS(manifestError(head + "output = o/{a{robot}}.csv\n"), "is not closed by a '}'");
  EXPECT_CONTAINS(manifestError(head + "name = {}\noutput = o{robot}\n"),
                  "jobs.ini:4 [sweep s]: name = '{}': unknown placeholder {}");
  EXPECT_CONTAINS(manifestError(head), "jobs.ini:1 [sweep s]: the sweep has no output template");
  EXPECT_CONTAINS(manifestError(head + "output = o.csv\n"),
                  "jobs.ini:1 [sweep s: o.csv] (robot = scara): the job name 'o.csv' is already "
                  "used by jobs.ini:1 [sweep s: o.csv] (robot = panda); job names must be unique: "
                  "add a placeholder of a varied key");
  EXPECT_CONTAINS(manifestError("[scara-x]\ninput = a.csv\noutput = j.csv\n" + head +
                                "name = {robot}-x\noutput = o{robot}.csv\n"),
                  "jobs.ini:4 [sweep s: scara-x] (robot = scara): the job name 'scara-x' is "
                  "already used by jobs.ini:1 [scara-x];");
  EXPECT_CONTAINS(manifestError("[sweep s]\nvary scale = 1 | 2\noutput = o{scale}.csv\n"),
                  "jobs.ini:1 [sweep s: o1.csv]: the job has no input");
}

TEST(BatchSweep, DuplicateNamesShowTheItemsThatTellTheJobsApart) {
  const fs::path dir =
      fs::temp_directory_path() / ("haptictwin-sweep-dup-" + std::to_string(::getpid()));
  fs::create_directories(dir / "a");
  fs::create_directories(dir / "b");
  std::ofstream(dir / "a/x.csv") << "t\n";
  std::ofstream(dir / "b/x.csv") << "t\n";
  const std::string d = dir.string();
  EXPECT_CONTAINS(manifestError("[sweep x]\nvary scale = 1\nvary input = " + d +
                                "/*/x.csv\noutput = o/{scale}-{input.stem}.csv\n"),
                  "jobs.ini:1 [sweep x: o/1-x.csv] (scale = 1, input = " + d +
                      "/b/x.csv): the job name 'o/1-x.csv' is already used by jobs.ini:1 [sweep "
                      "x: o/1-x.csv] (scale = 1, input = " +
                      d + "/a/x.csv)");
  fs::remove_all(dir);
}

TEST(BatchSweep, NearMissSectionNamesAreRefusedNotRunAsJobs) {
  const std::string body = "input = a.csv\noutput = o/{scale}.csv\n";
  for (const char* header : {"[sweep]", "[sweep ]", "[Sweep x]", "[sweep\tx]", "[sweep  x]",
                             "[SWEEP x]", "[robot]", "[Robot r]", "[robot  r]"}) {
    const std::string e = manifestError(std::string(header) + "\n" + body);
    EXPECT_CONTAINS(e, "jobs.ini:1: [");
    EXPECT_TRUE(e.find("]: write [sweep NAME] (one blank, then the name)") != std::string::npos ||
                e.find("]: write [robot NAME] (one blank, then the name)") != std::string::npos)
        << header << ": " << e;
  }
  // Names that only begin like one are jobs.
  EXPECT_EQ(readManifestText("[sweeps]\ninput = a.csv\noutput = o.csv\n").size(), 1u);
  EXPECT_EQ(readManifestText("[robotic]\ninput = a.csv\noutput = o.csv\n").size(), 1u);
}

TEST(BatchSweep, VaryLinesAndPlaceholdersInAJobSectionAreRefused) {
  EXPECT_CONTAINS(manifestError("[j]\ninput = a.csv\noutput = o.csv\nvary scale = 1 | 2\n"),
                  "jobs.ini:4 [j]: 'vary scale': vary lines belong in a [sweep NAME] section");
  EXPECT_CONTAINS(manifestError("[j]\ninput = a.csv\noutput = o/{scale}.csv\n"),
                  "jobs.ini:1 [j]: output 'o/{scale}.csv' holds a brace: {KEY} placeholders are "
                  "for [sweep NAME] sections");
  EXPECT_CONTAINS(manifestError("[j-{scale}]\ninput = a.csv\noutput = o.csv\n"),
                  "jobs.ini:1 [j-{scale}]: name 'j-{scale}' holds a brace");
  EXPECT_CONTAINS(manifestError("[j]\ninput = a.csv\noutput = o}.csv\n"), "holds a brace");
}

TEST(BatchSweep, AGlobThatMatchesNothingIsRefusedNamingThePattern) {
  EXPECT_CONTAINS(manifestError("[sweep s]\noutput = o{input.index}\nvary input = a.csv | "
                                "/nonexistent-haptictwin/*.csv\n"),
                  "jobs.ini:3 [sweep s] item 2: the pattern '/nonexistent-haptictwin/*.csv' "
                  "matches no regular file");
  // Only input and urdf take globs: elsewhere a '*' is the key's own parser's to judge.
  EXPECT_CONTAINS(
      manifestError("[sweep s]\ninput = a.csv\noutput = o{scale}\nvary scale = 1 | *\n"),
      "jobs.ini:4 [sweep s] item 2: scale = *");
}

TEST(BatchSweep, AProductOverTheBoundIsRefusedBeforeExpanding) {
  const std::string one_job = "[a]\ninput = a.csv\noutput = a.out\n";  // lines 1-3
  const std::string sweep =
      "[sweep s]\ninput = a.csv\nvary scale = 1 | 2 | 3\nvary dt = 0.001 | 0.002 | 0.003 | 0.004\n"
      "output = o{scale}-{dt}\n";
  EXPECT_EQ(readManifestText(one_job + sweep, 13).size(), 13u);
  EXPECT_EQ(manifestError(one_job + sweep, 12),
            "jobs.ini:4 [sweep s]: expands to 3 x 4 = 12 jobs, 13 with the jobs before it: more "
            "than 12 (the limit); split the manifest");
  EXPECT_CONTAINS(manifestError(sweep + one_job, 12), "jobs.ini:6: more than 12 jobs (the limit)");
  // The real bound: 10^5 jobs and one before them, refused without building any.
  std::string ten;
  for (int i = 1; i <= 10; ++i) ten += (i > 1 ? " | " : "") + std::to_string(i);
  std::string big = one_job + "[sweep big]\ninput = a.csv\noutput = o\n";
  for (const char* key : {"m-main", "m-other", "d-joint", "d-cart-p", "d-cart-theta"}) {
    big += std::string("vary ") + key + " = " + ten + "\n";
  }
  EXPECT_EQ(manifestError(big),
            "jobs.ini:4 [sweep big]: expands to 10 x 10 x 10 x 10 x 10 = 100000 jobs, 100001 "
            "with the jobs before it: more than 100000 (the limit); split the manifest");
  // A product beyond 64 bits.
  std::string ones = "1";
  for (int i = 1; i < 4000; ++i) ones += "|1";
  std::string huge = "[sweep h]\ninput = a.csv\noutput = o\n";
  for (const char* key : {"m-main", "m-other", "d-joint", "d-cart-p", "d-cart-theta", "scale"}) {
    huge += std::string("vary ") + key + " = " + ones + "\n";
  }
  EXPECT_CONTAINS(manifestError(huge),
                  "jobs.ini:1 [sweep h]: expands to 4000 x 4000 x 4000 x 4000 x "
                  "4000 x 4000 = more than 18446744073709551615 jobs: more than "
                  "100000 (the limit)");
}

}  // namespace
}  // namespace haptictwin
