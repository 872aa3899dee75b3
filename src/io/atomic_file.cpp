#include "haptictwin/io/atomic_file.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <streambuf>
#include <vector>

#include "haptictwin/io/quote_input.hpp"

namespace haptictwin {
namespace {

std::string errnoText() {
  return std::strerror(errno);
}

// Directory (with its trailing '/', or empty) and name of a path.
std::pair<std::string, std::string> splitPath(const std::string& path) {
  const auto slash = path.rfind('/');
  if (slash == std::string::npos) return {"", path};
  return {path.substr(0, slash + 1), path.substr(slash + 1)};
}

// ".<name>.haptictwin-partial-": what every staging file of `path` starts with, in its directory.
std::string partialPrefix(const std::string& name) {
  return "." + name + ".haptictwin-partial-";
}

const char* describeMode(mode_t mode) {
  if (S_ISLNK(mode)) return "a symbolic link";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

void fsyncPath(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) return;  // a directory we cannot open: the rename is still atomic
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

void checkOutputTarget(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return;  // absent (or unreachable: creating will say)
  if (!S_ISREG(st.st_mode)) {
    throw std::runtime_error(shownPath(path) + ": refusing to write the output over " +
                             describeMode(st.st_mode) +
                             ": an output is replaced only when it is a regular file; choose "
                             "another path or remove it");
  }
}

namespace {

// The pid in `entry` when it is exactly `prefix` <pid> `sep` <n>, both whole decimal numbers;
// 0 otherwise (a user's "results.csv.tmp.1x" or "results.csv.tmp.1" is no staging file).
long stagingPid(const std::string& entry, const std::string& prefix, char sep) {
  if (entry.compare(0, prefix.size(), prefix) != 0) return 0;
  const std::string rest = entry.substr(prefix.size());
  const auto digits = [](const std::string& t) {
    return !t.empty() && t.size() <= 18 && t.find_first_not_of("0123456789") == std::string::npos;
  };
  const auto at = rest.find(sep);
  if (at == std::string::npos || !digits(rest.substr(0, at)) || !digits(rest.substr(at + 1))) {
    return 0;
  }
  return std::stol(rest.substr(0, at));
}

}  // namespace

std::vector<std::string> removeDeadPartials(const std::string& path) {
  const auto [dir, name] = splitPath(path);
  std::vector<std::string> removed;
  DIR* d = ::opendir(dir.empty() ? "." : dir.c_str());
  if (!d) return removed;
  while (const dirent* e = ::readdir(d)) {
    const std::string entry = e->d_name;
    // Also "<name>.tmp.<pid>.<n>", the staging name before issue 13, which a kill -9 left behind.
    long pid = stagingPid(entry, partialPrefix(name), '-');
    if (pid == 0) pid = stagingPid(entry, name + ".tmp.", '.');
    if (pid <= 0 || pid > std::numeric_limits<pid_t>::max() || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // still running
    if (std::remove((dir + entry).c_str()) == 0) removed.push_back(dir + entry);
  }
  ::closedir(d);
  return removed;
}

// A stream buffer over a file descriptor: the staging file is written through the descriptor
// that created it, never reopened by name (a link planted there would be followed).
class StagedFile::FdBuffer : public std::streambuf {
 public:
  explicit FdBuffer(int fd) : fd_(fd), buffer_(std::size_t{1} << 16) { reset(); }
  /// errno of the first failed write, 0 when none.
  int getError() const { return error_; }

 protected:
  int_type overflow(int_type ch) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(ch, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(ch);
      pbump(1);
    }
    return traits_type::not_eof(ch);
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  void reset() { setp(buffer_.data(), buffer_.data() + buffer_.size()); }
  bool drain() {
    for (const char* p = pbase(); p < pptr();) {
      const ssize_t n = ::write(fd_, p, static_cast<std::size_t>(pptr() - p));
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        error_ = errno;
        return false;
      }
      p += n;
    }
    reset();
    return true;
  }

  int fd_;
  std::vector<char> buffer_;
  int error_ = 0;
};

StagedFile::StagedFile(std::string path) : path_(std::move(path)) {
  static std::atomic<unsigned> counter{0};
  checkOutputTarget(path_);
  const auto [dir, name] = splitPath(path_);
  staging_ = dir + partialPrefix(name) + std::to_string(::getpid()) + "-" +
             std::to_string(counter.fetch_add(1));
  // O_EXCL | O_NOFOLLOW: never write through something planted at the staging name; the file
  // is written through this descriptor only.
  fd_ = ::open(staging_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (fd_ < 0)
    throw std::runtime_error(shownPath(path_) + ": cannot create file (" + errnoText() + ")");
  buffer_ = std::make_unique<FdBuffer>(fd_);
  out_.rdbuf(buffer_.get());  // clears the bad state of the null buffer
}

StagedFile::~StagedFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!published_) std::remove(staging_.c_str());
}

void StagedFile::finish() {
  if (finished_) return;
  out_.flush();
  if (!out_) {
    errno = buffer_->getError();
    throw std::runtime_error(shownPath(path_) + ": write failed (" + errnoText() + ")");
  }
  if (::fsync(fd_) != 0)
    throw std::runtime_error(shownPath(path_) + ": write failed (" + errnoText() + ")");
  finished_ = true;
}

void StagedFile::publish() {
  finish();
  checkOutputTarget(path_);
  struct stat written {
  }, named{};
  if (::fstat(fd_, &written) != 0 || ::lstat(staging_.c_str(), &named) != 0 ||
      written.st_dev != named.st_dev || written.st_ino != named.st_ino) {
    throw std::runtime_error(shownPath(path_) + ": the staging file " + shownPath(staging_) +
                             " was replaced while it was written: refusing to publish it");
  }
  if (std::rename(staging_.c_str(), path_.c_str()) != 0) {
    throw std::runtime_error(shownPath(path_) + ": cannot rename temporary file into place (" +
                             errnoText() + ")");
  }
  published_ = true;
  ::close(fd_);
  fd_ = -1;
  const std::string dir = splitPath(path_).first;
  fsyncPath(dir.empty() ? "." : dir, O_RDONLY | O_DIRECTORY);
}

void publishWithMarkerLast(const std::vector<StagedFile*>& data, StagedFile& marker,
                           const std::function<void(const std::string&)>& after_each) {
  for (StagedFile* f : data) f->finish();
  marker.finish();
  if (after_each) after_each("");  // tests: the moment before the publication
  // Everything that can fail is done before the old marker goes: contents finished and fsynced,
  // every target checked again (it may have changed while the job ran). Left: a rename in the
  // same directory failing after these checks (docs/batch.md).
  for (StagedFile* f : data) checkOutputTarget(f->getPath());
  checkOutputTarget(marker.getPath());
  if (std::remove(marker.getPath().c_str()) != 0 && errno != ENOENT) {
    throw std::runtime_error(marker.getPath() + ": cannot remove the previous file (" +
                             errnoText() + ")");
  }
  for (StagedFile* f : data) {
    f->publish();
    if (after_each) after_each(f->getPath());
  }
  marker.publish();
  if (after_each) after_each(marker.getPath());
}

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  StagedFile file(path);
  write(file.stream());
  file.publish();
}

}  // namespace haptictwin
