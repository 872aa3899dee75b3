// The batch manifest parser on hostile input: '#' inside values, duplicate keys and job names,
// over-long lines, too many jobs, a byte-order mark, NUL bytes, a directory, out-of-range
// numbers. Each refusal names the source and the line(s).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <sstream>

#include "batch_manifest.hpp"
#include "haptictwin/io/text_fields.hpp"
#include "manifest_text.hpp"

namespace haptictwin {
namespace {

namespace fs = std::filesystem;
using app::BatchJob;

std::vector<BatchJob> read(const std::string& text, std::size_t max_jobs = app::kMaxManifestJobs) {
  return test::readManifestText(text, max_jobs);
}

std::string errorFor(const std::string& text, std::size_t max_jobs = app::kMaxManifestJobs) {
  return test::manifestError(text, max_jobs);
}

TEST(BatchManifest, AHashInsideAValueIsPartOfTheValue) {
  const std::vector<BatchJob> jobs = read(
      "# a whole-line comment\n"
      "; another\n"
      "[j]\n"
      "input = logs/#2.csv\n"
      "output = runs/#3.csv\n"
      "scale = 0.05   # a comment after a blank\n"
      "   # indented comment\n");
  ASSERT_EQ(jobs.size(), 1u);
  EXPECT_EQ(jobs[0].input, "logs/#2.csv");
  EXPECT_EQ(jobs[0].output, "runs/#3.csv");
  EXPECT_EQ(jobs[0].twin.model.scale, 0.05);
}

TEST(BatchManifest, ACommentAfterAPathIsRefusedNotCutSilently) {
  // "runs/take #3.csv" would have been cut to "runs/take": a path keeps no inline comment.
  for (const char* line : {"output = runs/take #3.csv\n", "output = out.csv   # a note\n",
                           "input = logs/a.csv #x\n", "urdf = r.urdf\t# x\n"}) {
    const std::string text = std::string(line).rfind("output", 0) == 0
                                 ? "[j]\ninput = a.csv\n" + std::string(line)
                                 : "[j]\noutput = o.csv\n" + std::string(line);
    const std::string msg = errorFor(text);
    EXPECT_NE(msg.find("jobs.ini:3: "), std::string::npos) << line << msg;
    EXPECT_NE(msg.find("would be cut as a comment"), std::string::npos) << line << msg;
  }
}

TEST(BatchManifest, AKeyGivenTwiceInOneJobIsRefusedNamingBothLines) {
  const std::string e = errorFor("[j]\ninput = a.csv\noutput = first.csv\noutput = second.csv\n");
  // The message of a key given twice in a --config file (keyGivenTwice), with the job.
  EXPECT_EQ(e,
            "jobs.ini:4: 'output' is already set at line 3 in jobs.ini:1 [j]; a key may appear "
            "once (remove one of the lines)");
  // The same key in two jobs is fine.
  EXPECT_EQ(read("[a]\ninput = a.csv\noutput = a.out\n[b]\ninput = a.csv\noutput = b.out\n").size(),
            2u);
}

TEST(BatchManifest, TwoJobsWithOneNameAreRefusedNamingBothLines) {
  const std::string e =
      errorFor("[same]\ninput = a.csv\noutput = a.out\n\n[same]\ninput = b.csv\noutput = b.out\n");
  EXPECT_NE(e.find("jobs.ini:5 [same]: the job name 'same' is already used by jobs.ini:1 [same]"),
            std::string::npos)
      << e;
}

TEST(BatchManifest, ALineLongerThanTheBoundIsRefused) {
  const std::string value(kMaxKeyValueLineBytes, 'p');
  const std::string e = errorFor("[j]\ninput = " + value + "\noutput = a.out\n");
  EXPECT_NE(e.find("jobs.ini:2: line longer than " + std::to_string(kMaxKeyValueLineBytes) +
                   " bytes (starts 'input = ppp"),
            std::string::npos)
      << e;
  EXPECT_LT(e.size(), 200u) << e;
}

TEST(BatchManifest, MoreJobsThanTheBoundAreRefused) {
  std::string text;
  for (int i = 0; i < 4; ++i) {
    text += "[j" + std::to_string(i) + "]\ninput = a.csv\noutput = o" + std::to_string(i) + "\n";
  }
  EXPECT_EQ(read(text, 4).size(), 4u);
  const std::string e = errorFor(text + "[j4]\n", 4);
  EXPECT_NE(e.find("jobs.ini:13: more than 4 jobs"), std::string::npos) << e;
}

TEST(BatchManifest, AByteOrderMarkAndCrLfAreAccepted) {
  const std::vector<BatchJob> jobs = read("\xEF\xBB\xBF[j]\r\ninput = a.csv\r\noutput = a.out\r\n");
  ASSERT_EQ(jobs.size(), 1u);
  EXPECT_EQ(jobs[0].name, "j");
  EXPECT_EQ(jobs[0].output, "a.out");
}

TEST(BatchManifest, BinaryInputIsRefusedAndEscaped) {
  std::string e = errorFor(std::string("[j]\ninput = a\0.csv\n", 19));
  EXPECT_NE(e.find("jobs.ini:2: NUL byte at column 10: not a text file"), std::string::npos) << e;
  e = errorFor("[j]\n\x1b[2J\xff\n");
  EXPECT_NE(e.find("jobs.ini:2: expected key = value, got '\\x1b[2J\\xff'"), std::string::npos)
      << e;
}

TEST(BatchManifest, ADirectoryIsNamedAsADirectory) {
  const fs::path dir =
      fs::temp_directory_path() / ("haptictwin-manifest-dir-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  try {
    app::readManifest(dir.string());
    FAIL() << "a directory was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(dir.string() + ": is a directory"), std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

TEST(BatchManifest, NumbersOutsideTheirRangeAreRefusedNamingKeyValueAndRange) {
  std::string e = errorFor("[j]\ninput = a.csv\noutput = a.out\nm-main = -1\n");
  EXPECT_NE(
      e.find("jobs.ini:4 [j]: m-main = -1: -1 kg is outside the accepted range (0, 1e+06] kg"),
      std::string::npos)
      << e;
  e = errorFor("[j]\ninput = a.csv\noutput = a.out\nscale = 1e300\n");
  EXPECT_NE(
      e.find("jobs.ini:4 [j]: scale = 1e300: 1e+300 is outside the accepted range [0.001, 1000]"),
      std::string::npos)
      << e;
  e = errorFor("[j]\ninput = a.csv\noutput = a.out\nd-joint = nan\n");
  EXPECT_NE(e.find("jobs.ini:4 [j]: d-joint = nan: 'nan' is not a finite number"),
            std::string::npos)
      << e;
  e = errorFor("[j]\ninput = a.csv\noutput = a.out\nX_HR = 0,0,0,0,0,\x01\n");
  EXPECT_NE(e.find("jobs.ini:4 [j]: X_HR = '0,0,0,0,0,\\x01': '\\x01' in '0,0,0,0,0,\\x01' "
                   "is not a finite number"),
            std::string::npos)
      << e;
  e = errorFor("[j]\ninput = a.csv\noutput = a.out\nwaypoint-tolerance = -0.1\n");
  EXPECT_NE(e.find("waypoint-tolerance = -0.1: -0.1 rad or m is outside"), std::string::npos) << e;
}

TEST(BatchManifest, ABadNumberIsNamedByItsManifestKeyOnly) {
  // The message names the key once, as the manifest writes it: no option of some other name.
  for (const char* key : {"dt", "settle", "scale", "waypoint-tolerance", "m-main"}) {
    const std::string e =
        errorFor(std::string("[j]\ninput = a.csv\noutput = a.out\n") + key + " = fast\n");
    EXPECT_NE(e.find(std::string("jobs.ini:4 [j]: ") + key + " = fast: 'fast' is not a"),
              std::string::npos)
        << e;
    EXPECT_EQ(e.find("--"), std::string::npos) << e;
  }
}

}  // namespace
}  // namespace haptictwin
