#include "fuzz_support.hpp"

#include <sys/mman.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace haptictwin::fuzz {
namespace {

// Byte index of the first invalid UTF-8 sequence, or size if the text is valid.
std::size_t firstInvalidUtf8(const unsigned char* s, std::size_t size) {
  std::size_t i = 0;
  while (i < size) {
    const unsigned char c = s[i];
    std::size_t more = 0;  // continuation bytes after the lead byte c
    if (c < 0x80) {
      more = 0;
    } else if (c >= 0xC2 && c <= 0xDF) {
      more = 1;
    } else if (c >= 0xE0 && c <= 0xEF) {
      more = 2;
    } else if (c >= 0xF0 && c <= 0xF4) {
      more = 3;
    } else {
      return i;
    }
    for (std::size_t k = 1; k <= more; ++k) {
      if (i + k >= size || (s[i + k] & 0xC0) != 0x80) return i;
    }
    i += more + 1;
  }
  return size;
}

// The first 200 bytes of s with non-printable bytes as \xNN, for the finding's own report.
std::string excerpt(const unsigned char* s, std::size_t size) {
  std::string out;
  for (std::size_t i = 0; i < size && i < 200; ++i) {
    if (s[i] >= 0x20 && s[i] < 0x7F) {
      out += static_cast<char>(s[i]);
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02X", s[i]);
      out += hex;
    }
  }
  return out;
}

bool messagesChecked() {
  const char* v = std::getenv("HAPTICTWIN_FUZZ_MESSAGES");
  return v == nullptr || std::strcmp(v, "0") != 0;
}

}  // namespace

void finding(const std::string& what) {
  std::fprintf(stderr, "FUZZ FINDING: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

void checkMessage(const char* message) {
  static const bool checked = messagesChecked();
  if (!checked) return;
  const std::size_t size = std::strlen(message);
  const auto* bytes = reinterpret_cast<const unsigned char*>(message);
  const std::string head = excerpt(bytes, size);
  if (size > kMaxMessageBytes) {
    finding("error message of " + std::to_string(size) + " bytes (limit " +
            std::to_string(kMaxMessageBytes) + "): input echoed unshortened? It starts: " + head);
  }
  for (std::size_t i = 0; i < size; ++i) {
    const unsigned char c = bytes[i];
    if ((c < 0x20 && c != '\n' && c != '\t') || c == 0x7F) {
      finding("error message holds the raw control byte " + std::to_string(c) + " at " +
              std::to_string(i) + ": input echoed unescaped? It starts: " + head);
    }
  }
  const std::size_t bad = firstInvalidUtf8(bytes, size);
  if (bad != size) {
    finding("error message is not valid UTF-8 at byte " + std::to_string(bad) +
            ": binary input echoed raw? It starts: " + head);
  }
}

const std::string& writeInputFile(const std::uint8_t* data, std::size_t size) {
  static const int fd = memfd_create("haptictwin-fuzz-input", 0);
  static const std::string path = "/proc/self/fd/" + std::to_string(fd);
  if (fd < 0) finding("memfd_create failed");
  if (ftruncate(fd, 0) != 0) finding("ftruncate of the input memfd failed");
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = pwrite(fd, data + done, size - done, static_cast<off_t>(done));
    if (n <= 0) finding("pwrite to the input memfd failed");
    done += static_cast<std::size_t>(n);
  }
  return path;
}

}  // namespace haptictwin::fuzz
