#include "sweep_glob.hpp"

#include <glob.h>
#include <sys/stat.h>

#include <algorithm>
#include <memory>
#include <stdexcept>

#include "haptictwin/io/quote_input.hpp"

namespace haptictwin::app {

bool isGlobPattern(const std::string& item) {
  return item.find_first_of("*?[") != std::string::npos;
}

std::vector<std::string> globRegularFiles(const std::string& pattern, const std::string& where,
                                          std::size_t max_matches) {
  glob_t g{};
  const std::unique_ptr<glob_t, void (*)(glob_t*)> freed(&g, globfree);
  // Unreadable directories are skipped (no GLOB_ERR): a pattern names what it can see.
  const int rc = glob(pattern.c_str(), 0, nullptr, &g);
  if (rc == GLOB_NOSPACE) {
    throw std::runtime_error(where + ": the pattern " + quoteInput(pattern) +
                             " ran out of memory while matching");
  }
  std::vector<std::string> files;
  for (std::size_t i = 0; rc == 0 && i < g.gl_pathc; ++i) {
    struct stat st {};
    if (::stat(g.gl_pathv[i], &st) != 0 || !S_ISREG(st.st_mode)) continue;
    if (files.size() == max_matches) {
      throw std::runtime_error(
          where + ": the pattern " + quoteInput(pattern) + " matches more than " +
          std::to_string(max_matches) +
          " files (what is left of the limit of jobs in a manifest); narrow it");
    }
    files.emplace_back(g.gl_pathv[i]);
  }
  if (files.empty()) {
    throw std::runtime_error(where + ": the pattern " + quoteInput(pattern) +
                             " matches no regular file (relative to the working directory, "
                             "like every path of the manifest)");
  }
  std::sort(files.begin(), files.end());  // bytewise, whatever the locale
  return files;
}

}  // namespace haptictwin::app
