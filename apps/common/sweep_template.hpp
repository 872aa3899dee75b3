// The `name` and `output` templates of a manifest's [sweep NAME] section (docs/batch.md,
// "Sweeps"): text with {placeholder}s that each expanded job fills in ({robot}, {scale},
// {input.stem}, ...), and {{ and }} for literal braces.
#pragma once

#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace haptictwin::app {

class SweepTemplate {
 public:
  SweepTemplate() = default;
  /// Parses `text` (the value of `key` at `where`, "jobs.ini:5 [sweep s]"). Throws
  /// std::runtime_error naming where, the key and the template for an unbalanced brace, and for
  /// a placeholder not in `known` (with the closest known ones; `explain(placeholder)` may say
  /// more, e.g. that its key is not set in this sweep, or return "").
  SweepTemplate(const std::string& text, const std::string& key, const std::string& where,
                const std::set<std::string>& known,
                const std::function<std::string(const std::string&)>& explain = {});

  /// The text with each placeholder replaced by its value in `values` (every placeholder the
  /// constructor accepted must be there).
  std::string render(const std::map<std::string, std::string>& values) const;

  /// The placeholders it uses, in order of first use.
  const std::vector<std::string>& placeholders() const { return placeholders_; }

 private:
  struct Piece {
    bool is_placeholder = false;
    std::string text;  ///< literal text, or the placeholder's name
  };
  std::vector<Piece> pieces_;
  std::vector<std::string> placeholders_;
};

/// The file name of `path` without its directory and its last extension ("logs/a.b.csv" ->
/// "a.b"; "logs/.hidden" -> ".hidden"): {KEY.stem}.
std::string pathStem(const std::string& path);

}  // namespace haptictwin::app
