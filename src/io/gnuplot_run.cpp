#include "haptictwin/io/gnuplot_run.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>

namespace haptictwin {
namespace {

// What the shell's status of `gnuplot ...` means, for *why. `what` names the script.
std::string gnuplotFailure(int status, const std::string& what) {
  if (status == -1) return "cannot start gnuplot on " + what + ": " + std::strerror(errno);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) {
    return "gnuplot not found on PATH (install it: tools/install-deps.sh, or apt-get install "
           "gnuplot-nox); needed for " +
           what;
  }
  if (WIFEXITED(status)) {
    return "gnuplot failed (exit " + std::to_string(WEXITSTATUS(status)) + ") on " + what;
  }
  return "gnuplot failed (status " + std::to_string(status) + ") on " + what;
}

// `s` as one word for /bin/sh: single-quoted, a ' written '\'' (a path may hold any byte).
std::string shellQuoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += (c == '\'' ? std::string("'\\''") : std::string(1, c));
  return out + "'";
}

// The first bytes of a file (gnuplot's error messages), "" when it cannot be read.
std::string readHead(const std::string& path, std::size_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  std::string text(max_bytes, '\0');
  in.read(&text[0], static_cast<std::streamsize>(max_bytes));
  text.resize(static_cast<std::size_t>(in.gcount()));
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  return text;
}

// A private directory for one run's script and messages, removed with its files on scope exit.
class TempDir {
 public:
  TempDir() {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/haptictwin-gnuplot-XXXXXX";
    if (::mkdtemp(&pattern[0]) != nullptr) path_ = pattern;
  }
  ~TempDir() {
    if (path_.empty()) return;
    std::remove(file("script.gp").c_str());
    std::remove(file("stderr.txt").c_str());
    ::rmdir(path_.c_str());
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  bool ok() const { return !path_.empty(); }
  std::string file(const char* name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

}  // namespace

std::string gnuplotQuoted(const std::string& s) {
  std::string out;
  for (char c : s) out += (c == '\'' ? std::string("''") : std::string(1, c));
  return out;
}

bool runGnuplot(const std::string& script_path, std::string* why) {
  const std::string cmd = "gnuplot " + shellQuoted(script_path) + " 2>&1";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    if (why) *why = gnuplotFailure(rc, script_path);
    return false;
  }
  return true;
}

bool runGnuplotCapturing(const std::string& script, std::string* output, std::string* why,
                         std::size_t max_output_bytes) {
  output->clear();
  auto fail = [&](const std::string& reason) {
    output->clear();
    if (why) *why = reason;
    return false;
  };
  TempDir dir;
  if (!dir.ok())
    return fail(std::string("cannot create a temporary directory for gnuplot: ") +
                std::strerror(errno));
  const std::string script_path = dir.file("script.gp"), err_path = dir.file("stderr.txt");
  {
    std::ofstream out(script_path, std::ios::binary);
    out << script;
    if (!out.flush()) return fail("cannot write the gnuplot script " + script_path);
  }
  const std::string cmd = "gnuplot " + shellQuoted(script_path) + " 2>" + shellQuoted(err_path);
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) return fail(gnuplotFailure(-1, "the plot script"));
  char buf[1 << 16];
  bool too_big = false;
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof(buf), pipe)) > 0) {
    if (output->size() + n > max_output_bytes) {
      too_big = true;  // closing the pipe ends gnuplot (SIGPIPE)
      break;
    }
    output->append(buf, n);
  }
  const int status = ::pclose(pipe);
  if (too_big) {
    return fail("gnuplot wrote more than " + std::to_string(max_output_bytes) +
                " bytes for the plot: refused (too many points or too large a size)");
  }
  if (status != 0) {
    const std::string messages = readHead(err_path, 2000);
    return fail(gnuplotFailure(status, "the plot script") +
                (messages.empty() ? std::string() : ": " + messages));
  }
  return true;
}

}  // namespace haptictwin
