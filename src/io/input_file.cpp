#include "haptictwin/io/input_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "haptictwin/io/quote_input.hpp"

namespace haptictwin {
namespace {

// The target of the symbolic link `path`, or "" when it cannot be read.
std::string linkTarget(const std::string& path) {
  std::vector<char> buffer(4096);
  const ssize_t n = ::readlink(path.c_str(), buffer.data(), buffer.size());
  return n <= 0 ? "" : std::string(buffer.data(), static_cast<std::size_t>(n));
}

std::string notRegular(const char* kind) {
  return std::string("is ") + kind + ", not a regular file (write it to a file first)";
}

}  // namespace

std::string openFailure(int err) {
  return std::string("cannot open it: ") + std::strerror(err);
}

std::string inputFileProblem(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int err = errno;
    struct stat link {};
    if (err == ENOENT && ::lstat(path.c_str(), &link) == 0 && S_ISLNK(link.st_mode)) {
      return "is a symbolic link to " + quoteInput(linkTarget(path)) +
             ", which does not exist (a dangling link)";
    }
    return err == ENOENT ? "no such file" : openFailure(err);
  }
  if (S_ISREG(st.st_mode)) return "";
  if (S_ISDIR(st.st_mode)) return "is a directory, not a file";
  if (S_ISFIFO(st.st_mode)) return notRegular("a FIFO (named pipe)");
  if (S_ISSOCK(st.st_mode)) return notRegular("a socket");
  if (S_ISCHR(st.st_mode)) return notRegular("a character device");
  if (S_ISBLK(st.st_mode)) return notRegular("a block device");
  return "is not a regular file (write it to a file first)";
}

}  // namespace haptictwin
