// The timed CSV readers (wrench logs, target paths) on hostile input: a byte-order mark, a
// directory, binary bytes, huge fields and lines, NUL bytes, negative times, row bounds. Each
// refusal names the source and the line; input is echoed escaped and shortened.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/io/text_lines.hpp"
#include "haptictwin/io/timed_csv.hpp"

namespace haptictwin {
namespace {

namespace fs = std::filesystem;

const std::string kHeader = "time_s,f_F_H_x,f_F_H_y,f_F_H_z,m_F_H_x,m_F_H_y,m_F_H_z\n";

std::vector<TimedRow> read(const std::string& text, std::size_t max_rows = kMaxTimedCsvRows) {
  std::istringstream in(text);
  return readTimedCsv(in, "log.csv", wrenchLogColumns(), max_rows);
}

// The message readTimedCsv throws for `text` ("" when it reads it).
std::string errorFor(const std::string& text, std::size_t max_rows = kMaxTimedCsvRows) {
  try {
    read(text, max_rows);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

bool allPrintable(const std::string& s) {
  for (char c : s) {
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) return false;
  }
  return true;
}

TEST(QuoteInput, EscapesNonPrintableBytesAndShortensLongText) {
  EXPECT_EQ(quoteInput("abc"), "'abc'");
  EXPECT_EQ(quoteInput(std::string("a\x01\xff\n'", 5)), "'a\\x01\\xff\\n\\''");
  const std::string huge(1 << 20, 'x');
  const std::string q = quoteInput(huge);
  EXPECT_EQ(q, "'" + std::string(kMaxQuotedInputBytes, 'x') + "'... (1048576 bytes)");
  EXPECT_EQ(shownInput("fast"), "fast");
  EXPECT_EQ(shownInput("a\x01"), "'a\\x01'");
  EXPECT_EQ(shownInput(huge), q);
  // A path is shown whole up to PATH_MAX, so that a real one is never cut; binary is escaped.
  const std::string long_path = "/tmp/" + std::string(200, 'p') + "/out.csv";
  EXPECT_EQ(shownPath(long_path), long_path);
  EXPECT_EQ(shownPath("/tmp/a\x1b[2J.csv"), "'/tmp/a\\x1b[2J.csv'");
  EXPECT_EQ(shownPath(huge), "'" + huge.substr(0, kMaxQuotedPathBytes) + "'... (1048576 bytes)");
}

// Cutting plus escaping can give the quoted text exactly the length of the input plus two
// quotes; shownInput must still cut and escape (it decided by that length before).
TEST(QuoteInput, ShownInputDecidesByTheTextNotByTheQuotedLength) {
  // 94 printable bytes: cut to 80 + 2 quotes + "... (94 bytes)" (14) = 96 = 94 + 2.
  const std::string printable(94, 'a');
  EXPECT_EQ(shownInput(printable), "'" + std::string(80, 'a') + "'... (94 bytes)");
  // 97 bytes with one ESC among the first 80: 79 + 4 (\x1b) + 2 + "... (97 bytes)" (14) = 99.
  const std::string escaped = "a\x1b" + std::string(95, 'b');
  ASSERT_EQ(escaped.size(), 97u);
  const std::string shown = shownInput(escaped);
  EXPECT_EQ(shown, "'a\\x1b" + std::string(78, 'b') + "'... (97 bytes)");
  EXPECT_TRUE(allPrintable(shown)) << shown;
  // A quote or a backslash is not printed as written either: it would read as a delimiter.
  EXPECT_EQ(shownInput("a'b"), "'a\\'b'");
  EXPECT_EQ(shownInput(std::string(80, 'c')), std::string(80, 'c'));
}

// Blank lines are not bounded, so a file can have more than 2^31 lines: the counters are 64-bit
// (an int overflowed). Reading 2^31 lines would take tens of seconds, so the types are checked.
TEST(TextLineReader, LineNumbersDoNotOverflowPastTwoToTheThirtyOneLines) {
  using ReaderLine = decltype(std::declval<const TextLineReader&>().lineNumber());
  using RowLine = decltype(TimedRow::line);
  EXPECT_GE(std::numeric_limits<ReaderLine>::max(), std::numeric_limits<std::uint64_t>::max());
  EXPECT_GE(std::numeric_limits<RowLine>::max(), std::numeric_limits<std::uint64_t>::max());
  EXPECT_FALSE(std::numeric_limits<ReaderLine>::is_signed);
}

TEST(TimedCsv, AByteOrderMarkBeforeTheHeaderIsAccepted) {
  const std::vector<TimedRow> rows = read("\xEF\xBB\xBF" + kHeader + "0,1,2,3,4,5,6\n");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].values[5], 6.0);
  EXPECT_EQ(rows[0].line, 2);
}

// Before: "column 2 is 'x', expected 'f_F_H_x'", which does not say the file is the other kind.
TEST(TimedCsv, AFileOfTheOtherKindIsNamedAsSuch) {
  const std::string path_text = "time_s,x,y,z,roll,pitch,yaw\n0,0.1,0,0.5,0,0,0\n";
  try {
    read(path_text);
    FAIL() << "a target path was read as a wrench log";
  } catch (const TimedCsvKindError& e) {
    EXPECT_EQ(
        e.problem(),
        "log.csv:1: this is a target path (time_s,x,y,z,roll,pitch,yaw), read as a wrench log");
    EXPECT_EQ(std::string(e.what()), e.problem() + ": read it as a target path");
    EXPECT_EQ(e.found(), posePathColumns());
  }
  std::istringstream log(kHeader + "0,1,2,3,4,5,6\n");
  try {
    readTimedCsv(log, "w.csv", posePathColumns());
    FAIL() << "a wrench log was read as a target path";
  } catch (const TimedCsvKindError& e) {
    EXPECT_EQ(e.problem(),
              "w.csv:1: this is a wrench log (time_s,f_F_H_x,f_F_H_y,f_F_H_z,m_F_H_x,m_F_H_y,"
              "m_F_H_z), read as a target path");
    EXPECT_EQ(e.found(), wrenchLogColumns());
  }
  // A header that is neither keeps the column message.
  EXPECT_EQ(errorFor("time_s,x,y,z,roll,pitch,yawn\n0,0,0,0,0,0,0\n"),
            "log.csv:1: column 2 is 'x', expected 'f_F_H_x' (expected "
            "time_s,f_F_H_x,f_F_H_y,f_F_H_z,m_F_H_x,m_F_H_y,m_F_H_z)");
}

TEST(TimedCsv, ADirectoryIsNamedAsADirectory) {
  const fs::path dir =
      fs::temp_directory_path() / ("haptictwin-csv-dir-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  try {
    readTimedCsv(dir.string(), wrenchLogColumns());
    FAIL() << "a directory was read";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(dir.string() + ": is a directory"), std::string::npos) << what;
    EXPECT_EQ(what.find("empty"), std::string::npos) << what;
  }
  fs::remove_all(dir);
}

// The error a path gives as a wrench log.
std::string errorReading(const std::string& path) {
  try {
    readTimedCsv(path, wrenchLogColumns());
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

// Before: a dangling link was "no such file", an unopenable file "cannot open the file" (no
// reason), and every FIFO, socket or device "not a regular file (a device, FIFO or socket)".
TEST(TimedCsv, ADanglingLinkAFifoAndADeviceAreNamed) {
  const fs::path dir =
      fs::temp_directory_path() / ("haptictwin-csv-kinds-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string fifo = (dir / "log_fifo.csv").string(), link = (dir / "log_link.csv").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  fs::create_symlink(dir / "gone.csv", link);
  EXPECT_EQ(errorReading(fifo).rfind(fifo + ": is a FIFO (named pipe), not a regular file", 0), 0u)
      << errorReading(fifo);
  EXPECT_EQ(errorReading(link).rfind(link + ": is a symbolic link to '" +
                                         (dir / "gone.csv").string() + "', which does not exist",
                                     0),
            0u)
      << errorReading(link);
  EXPECT_EQ(errorReading("/dev/null").rfind("/dev/null: is a character device", 0), 0u)
      << errorReading("/dev/null");
  fs::remove_all(dir);
}

// Root reads any file: this runs only as another user (setpriv --reuid nobody ...).
TEST(TimedCsv, AnUnreadableFileSaysPermissionDenied) {
  if (::geteuid() == 0) GTEST_SKIP() << "root is not denied; run as another user";
  const fs::path dir =
      fs::temp_directory_path() / ("haptictwin-csv-perm-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "log.csv").string();
  std::ofstream(path) << kHeader;
  fs::permissions(path, fs::perms::none);
  EXPECT_EQ(errorReading(path).rfind(path + ": cannot open it: Permission denied (expected", 0), 0u)
      << errorReading(path);
  fs::remove_all(dir);
}

// The path is input too: every "file:line:" message names it escaped (it was echoed raw).
TEST(TimedCsv, ABinaryPathIsEscapedInTheMessages) {
  const fs::path dir =
      fs::temp_directory_path() / ("haptictwin-csv-path-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "log\x1b[2J\nx.csv").string();
  std::ofstream(path) << kHeader << "0,1,2,3,4,5\n";
  try {
    readTimedCsv(path, wrenchLogColumns());
    ADD_FAILURE() << "a row of 6 fields was read";
  } catch (const std::runtime_error& e) {
    const std::string shown = "'" + dir.string() + "/log\\x1b[2J\\nx.csv'";
    EXPECT_EQ(std::string(e.what()).rfind(shown + ":2: 6 fields, expected 7", 0), 0u) << e.what();
    EXPECT_TRUE(allPrintable(e.what())) << e.what();
  }
  fs::remove_all(dir);
}

TEST(TimedCsv, BinaryInputIsEscapedInTheMessage) {
  const std::string e = errorFor("time_s,\x01\x02\xfe\x1b[31m,b\n");
  EXPECT_NE(e.find("log.csv:1: column 2 is '\\x01\\x02\\xfe\\x1b[31m'"), std::string::npos) << e;
  EXPECT_TRUE(allPrintable(e)) << e;
}

TEST(TimedCsv, AHugeFieldIsEchoedShortened) {
  const std::string field(4000, '7');  // within the line bound, but no number (out of range)
  const std::string e = errorFor(kHeader + "0,1,2,3,4,5,z" + field + "\n");
  EXPECT_NE(e.find("log.csv:2: column 'm_F_H_z': 'z777"), std::string::npos) << e;
  EXPECT_NE(e.find("... (4001 bytes) is not a number"), std::string::npos) << e;
  EXPECT_LT(e.size(), 200u) << e;
}

TEST(TimedCsv, ANulByteMeansNotAText) {
  const std::string e = errorFor(kHeader + std::string("0,1,2\0,3,4,5,6\n", 15));
  EXPECT_NE(e.find("log.csv:2: NUL byte at column 6: not a text file"), std::string::npos) << e;
}

TEST(TimedCsv, ALineLongerThanTheBoundIsRefusedOneAtTheBoundIsRead) {
  const std::string row = "0,1,2,3,4,5,6";
  const std::string at_bound = row + std::string(kMaxTimedCsvLineBytes - row.size(), ' ');
  EXPECT_EQ(read(kHeader + at_bound + "\n").size(), 1u);
  const std::string e = errorFor(kHeader + at_bound + " \n");
  EXPECT_NE(e.find("log.csv:2: line longer than " + std::to_string(kMaxTimedCsvLineBytes) +
                   " bytes (starts '0,1,2,3,4,5,6"),
            std::string::npos)
      << e;
  EXPECT_LT(e.size(), 200u) << e;
}

TEST(TimedCsv, MoreRowsThanTheBoundAreRefused) {
  const std::string three = kHeader + "0,0,0,0,0,0,0\n1,0,0,0,0,0,0\n2,0,0,0,0,0,0\n";
  EXPECT_EQ(read(three, 3).size(), 3u);
  const std::string e = errorFor(three + "3,0,0,0,0,0,0\n", 3);
  EXPECT_NE(e.find("log.csv:5: more than 3 data rows"), std::string::npos) << e;
}

TEST(TimedCsv, ManyColumnsAreCountedNotStored) {
  const std::string e = errorFor(kHeader + "0" + std::string(3000, ',') + "\n");
  EXPECT_NE(e.find("log.csv:2: 3001 fields, expected 7"), std::string::npos) << e;
}

TEST(TimedCsv, NegativeAndOutOfRangeTimesAreRefused) {
  std::string e = errorFor(kHeader + "-0.5,0,0,0,0,0,0\n");
  EXPECT_NE(e.find("log.csv:2: time -0.5 s is negative"), std::string::npos) << e;
  e = errorFor(kHeader + "1e999,0,0,0,0,0,0\n");
  EXPECT_NE(e.find("log.csv:2: column 'time_s': '1e999' is outside the range of a double"),
            std::string::npos)
      << e;
  e = errorFor(kHeader + "0,0,0,0,0,0,0\n-inf,0,0,0,0,0,0\n");
  EXPECT_NE(e.find("log.csv:3: column 'time_s': '-inf' is not finite"), std::string::npos) << e;
}

TEST(TimedCsv, CrLfLineEndsAndBlankLinesAreRead) {
  const std::vector<TimedRow> rows = read(
      "time_s,f_F_H_x,f_F_H_y,f_F_H_z,m_F_H_x,m_F_H_y,m_F_H_z\r\n0,1,2,3,4,5,6\r\n\r\n1,0,0,0,0,0,"
      "0");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].line, 4);
}

}  // namespace
}  // namespace haptictwin
