// A DDS domain of its own for a test process, so that DDS tests running at the same time on one
// machine (ctest -j, or several checkouts) never see each other's participants: the first domain
// in [kFirstTestDomain, kFirstTestDomain + kTestDomains) whose lock file this process can
// flock() exclusively. The lock lasts as long as the process (released by the kernel at exit).
// tests/dds_test_domain.sh does the same for the shell tests.
#pragma once

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <stdexcept>
#include <string>

namespace haptictwin::test {

inline constexpr int kFirstTestDomain = 100;
inline constexpr int kTestDomains = 100;  // 100..199: RTPS ports 7400 + 250 * d + ... < 57400

/// The domain this process holds (the same on every call). Throws std::runtime_error when all
/// are taken.
inline int acquireTestDomain() {
  static const int domain = [] {
    for (int d = kFirstTestDomain; d < kFirstTestDomain + kTestDomains; ++d) {
      const std::string path = "/tmp/haptictwin-dds-domain-" + std::to_string(d) + ".lock";
      const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
      if (fd < 0) continue;
      ::fchmod(fd, 0666);  // shareable with other users whatever the umask (fails if not ours)
      if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return d;  // fd stays open: the lock is held
      ::close(fd);
    }
    throw std::runtime_error("acquireTestDomain: every DDS test domain in [100, 200) is taken");
  }();
  return domain;
}

}  // namespace haptictwin::test
