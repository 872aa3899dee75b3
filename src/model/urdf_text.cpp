#include "urdf_text.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <sstream>
#include <vector>

#include "haptictwin/errors.hpp"
#include "haptictwin/io/input_file.hpp"

namespace haptictwin::detail {
namespace {

std::string sizeText(std::size_t bytes) {
  return std::to_string(bytes) + " bytes";
}

// `actual` is "" or " (N bytes)".
std::string tooLarge(const std::string& source, const std::string& actual) {
  return source + ": the URDF file" + actual + " is larger than the limit of " +
         sizeText(kMaxUrdfBytes) + " (" + std::to_string(kMaxUrdfBytes >> 20) + " MiB)";
}

// One pass over the text, counting lines, with a stack of the open elements (at most
// kMaxUrdfElementDepth deep). Only what tinyxml needs to be safe is checked here.
class PreScan {
 public:
  PreScan(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  void run() {
    while (true) {
      const std::size_t lt = text_.find('<', pos_);
      if (lt == std::string_view::npos) break;
      advanceTo(lt);
      const std::string_view rest = text_.substr(pos_);
      if (startsWith(rest, "<!--")) {
        skipPast("-->", "a comment");
      } else if (startsWith(rest, "<![CDATA[")) {
        skipPast("]]>", "a CDATA section");
      } else if (startsWith(rest, "<?")) {
        skipPast("?>", "a processing instruction");
      } else if (startsWith(rest, "<!")) {
        skipPast(">", "a declaration");
      } else if (startsWith(rest, "</")) {
        const std::string_view name = rest.substr(2, rest.find_first_of(" \t\r\n>", 2) - 2);
        // A mismatched end tag is tinyxml's to report; then the open elements mean nothing.
        mismatched_ = mismatched_ || open_.empty() || open_.back().name != name;
        skipPast(">", "an end tag");
        if (!open_.empty()) open_.pop_back();
      } else {
        scanStartTag();
      }
    }
    if (!open_.empty() && !mismatched_) {
      unexpectedEnd("element <" + shownInput(open_.back().name) + "> opened at line " +
                    std::to_string(open_.back().line) + " is not closed");
    }
  }

 private:
  struct Open {
    std::string_view name;
    int line;
  };

  static bool startsWith(std::string_view s, std::string_view prefix) {
    return s.substr(0, prefix.size()) == prefix;
  }

  void advanceTo(std::size_t to) {
    line_ += static_cast<int>(std::count(text_.begin() + static_cast<std::ptrdiff_t>(pos_),
                                         text_.begin() + static_cast<std::ptrdiff_t>(to), '\n'));
    pos_ = to;
  }

  [[noreturn]] void unexpectedEnd(const std::string& what) {
    const std::string last = std::to_string(lastLineNumber(text_));
    throw ModelError(source_ + ":" + last + ": malformed XML: unexpected end of file at line " +
                     last + ": " + what + " (the file is truncated?)");
  }

  void skipPast(std::string_view token, const std::string& what) {
    const int start = line_;
    const std::size_t at = text_.find(token, pos_);
    if (at == std::string_view::npos) {
      unexpectedEnd(what + " opened at line " + std::to_string(start) + " is not closed");
    }
    advanceTo(at + token.size());
  }

  void scanStartTag() {
    const int start = line_;
    const std::size_t name_begin = pos_ + 1;
    std::size_t i = name_begin;
    while (i < text_.size() && std::strchr(" \t\r\n/>", text_[i]) == nullptr) ++i;
    const std::string_view name = text_.substr(name_begin, i - name_begin);
    int attributes = 0;
    for (; i < text_.size(); ++i) {
      const char c = text_[i];
      if (c == '"' || c == '\'') {
        const std::size_t close = text_.find(c, i + 1);
        if (close == std::string_view::npos) {
          advanceTo(i);
          unexpectedEnd("an attribute value of <" + shownInput(name) + "> opened at line " +
                        std::to_string(line_) + " is not closed");
        }
        i = close;
      } else if (c == '=' && ++attributes > kMaxUrdfAttributes) {
        advanceTo(i);
        throw ModelError(source_ + ":" + std::to_string(line_) + ": element <" + shownInput(name) +
                         "> has more than " + std::to_string(kMaxUrdfAttributes) +
                         " attributes, the limit per element");
      } else if (c == '>') {
        const bool self_closing = text_[i - 1] == '/';
        advanceTo(i + 1);
        if (self_closing) return;
        if (open_.size() >= static_cast<std::size_t>(kMaxUrdfElementDepth)) {
          throw ModelError(source_ + ":" + std::to_string(start) + ": element <" +
                           shownInput(name) + "> is nested deeper than " +
                           std::to_string(kMaxUrdfElementDepth) +
                           " levels, the limit for a URDF file");
        }
        open_.push_back({name, start});
        return;
      }
    }
    unexpectedEnd("the tag <" + shownInput(name) + "> opened at line " + std::to_string(start) +
                  " is not closed");
  }

  std::string_view text_;
  const std::string& source_;
  std::size_t pos_ = 0;
  int line_ = 1;
  std::vector<Open> open_;
  bool mismatched_ = false;
};

}  // namespace

int lastLineNumber(std::string_view text) {
  const auto newlines = std::count(text.begin(), text.end(), '\n');
  return static_cast<int>(newlines) + (!text.empty() && text.back() == '\n' ? 0 : 1);
}

std::string formatValue(double v) {
  std::ostringstream out;
  out.precision(10);
  out << v;
  return out.str();
}

std::string quoteList(const std::vector<std::string>& names, std::size_t max_names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i == max_names) {
      out += ", ... (" + std::to_string(names.size()) + " in all)";
      break;
    }
    out += (i ? ", " : "") + quoteInput(names[i]);
  }
  return out;
}

std::string readUrdfFile(const std::string& path) {
  const std::string expected = " (expected a URDF file)";
  const std::string problem = inputFileProblem(path);
  if (!problem.empty()) throw ModelError(shownPath(path) + ": " + problem + expected);
  errno = 0;
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                             &std::fclose);
  if (!file) throw ModelError(shownPath(path) + ": " + openFailure(errno) + expected);
  std::string text;
  std::vector<char> buffer(std::size_t{1} << 16);
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), file.get())) > 0) {
    if (text.size() + n > kMaxUrdfBytes) throw ModelError(tooLarge(shownPath(path), ""));
    text.append(buffer.data(), n);
  }
  if (std::ferror(file.get())) {
    throw ModelError(shownPath(path) +
                     ": error while reading the URDF file: " + std::strerror(errno));
  }
  return text;
}

void checkUrdfText(std::string_view text, const std::string& source) {
  if (text.size() > kMaxUrdfBytes)
    throw ModelError(tooLarge(source, " (" + sizeText(text.size()) + ")"));
  const std::size_t nul = text.find('\0');
  if (nul != std::string_view::npos) {
    const auto line =
        std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(nul), '\n') + 1;
    throw ModelError(source + ":" + std::to_string(line) +
                     ": not a text file (a NUL byte at byte offset " + std::to_string(nul) +
                     "); a URDF file is XML text");
  }
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) {
    throw ModelError(source + ": the URDF file is empty");
  }
  PreScan(text, source).run();
}

}  // namespace haptictwin::detail
