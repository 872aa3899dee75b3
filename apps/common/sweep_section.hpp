// The [sweep NAME] and [robot NAME] sections of a batch manifest (docs/batch.md, "Sweeps"), as
// read line by line: a sweep's fixed keys, its `vary KEY = a | b | ...` lines (each item checked
// by the key's own parser, globs expanded), its `name` and `output` templates; a robot's model
// keys. Expanding a sweep into jobs is sweep_expand.hpp's.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "key_value_lines.hpp"
#include "sweep_template.hpp"

namespace haptictwin::app {

/// The key of `vary robot`: its items name [robot NAME] sections or built-in models.
inline constexpr const char* kSweepRobotKey = "robot";

/// "sweep" for a [sweep NAME] header, "robot" for [robot NAME] (one blank, NAME non-empty, set
/// in `name`), "" for any other section (a job). A near miss ([sweep], [sweep  x], [Sweep x],
/// [sweep<tab>x], robot alike) would silently be a job: throws std::runtime_error naming `where`.
std::string sectionKind(const std::string& header, const std::string& where, std::string& name);

/// Whether `key` is a vary line's ("vary", "vary KEY").
bool isVaryKey(const std::string& key);

/// Whether the job key's value is a path or a name (a text entry of batchJobTable): a " #" may
/// be part of it ("runs/take #3.csv"), so a comment after it is refused, and {KEY.stem} exists.
bool takesAPathOrName(const std::string& key);

/// "a, b, c".
std::string joined(const std::vector<std::string>& names);

/// One key line of a sweep or a robot section.
struct SweepKey {
  std::string key;                 ///< a job key, or kSweepRobotKey
  std::vector<std::string> items;  ///< a fixed key's value; a vary line's items, globs expanded
  bool varied = false;
  std::uint64_t line = 0;
  std::string where;  ///< "jobs.ini:4 [sweep s]"
};

struct SweepSection {
  std::string name;
  std::string source;          ///< the manifest as shown in messages
  std::uint64_t line = 0;      ///< of the header
  std::vector<SweepKey> keys;  ///< in line order; `name` and `output` are the templates below
  std::optional<SweepKey> name_line, output_line;
  SweepTemplate name_template, output_template;  ///< set by finishSweep()

  /// "jobs.ini:3 [sweep s]"; with `job`, an expanded job's: "jobs.ini:3 [sweep s: job]".
  std::string where(const std::string& job = "") const;
  const SweepKey* find(const std::string& key) const;
};

/// Adds one key = value line (at `where`, "jobs.ini:4") to `sweep`. Throws std::runtime_error
/// naming the line (and the item) for an unknown key, an empty list or item, an item or value
/// its key's parser refuses, a key set twice, `vary name`/`vary output`, a model key beside
/// `vary robot`, a glob matching nothing or more than `max_items` files.
void addSweepLine(SweepSection& sweep, const KeyValueLine& kv, const std::string& where,
                  std::size_t max_items);

/// At the end of the section: requires the output template and parses both templates (throws
/// naming the line for an unknown placeholder or an unbalanced brace).
void finishSweep(SweepSection& sweep);

/// The number of jobs `sweep` expands to, the product of its vary lines, computed without
/// expanding. Throws std::runtime_error "jobs.ini:3 [sweep s]: expands to 3 x 1000 x 50 = 150000
/// jobs, 150012 with the jobs before it: more than 100000 (the limit); split the manifest" when
/// it and the `jobs_before` it exceed `max_jobs` (or overflow).
std::size_t sweepJobCount(const SweepSection& sweep, std::size_t jobs_before, std::size_t max_jobs);

/// A [robot NAME] section: the model keys of one robot (modelOptionTable), for `vary robot`.
struct RobotSection {
  std::string name;
  std::string where;           ///< "jobs.ini:12 [robot ur16e-tool]"
  std::vector<SweepKey> keys;  ///< fixed, in line order
};

/// Adds one key = value line to `robot`; throws naming the line for a key that is not a model
/// key, a bad value, or a key set twice.
void addRobotLine(RobotSection& robot, const KeyValueLine& kv, const std::string& where);

/// At the end of the section: a robot names a built-in model or a URDF (throws otherwise).
void finishRobot(const RobotSection& robot);

}  // namespace haptictwin::app
