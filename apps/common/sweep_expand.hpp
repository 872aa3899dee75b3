// A manifest's [sweep NAME] section expanded into its jobs (docs/batch.md, "Sweeps"): the
// cartesian product of its vary lines, each job a BatchJob exactly like a [job] section with
// the same keys.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "batch_job.hpp"
#include "sweep_section.hpp"

namespace haptictwin::app {

/// Appends the sweepJobCount() jobs of `sweep` to `jobs`, the first vary line outermost (the last
/// changes fastest), items in list order. Each job's settings are the sweep's keys in line order
/// (`vary robot`: the keys of its [robot NAME] section in `robots`, or model = NAME for a
/// built-in model), then output; its name is the name template's (default: the output) and its
/// where "jobs.ini:3 [sweep s: name]". Throws std::runtime_error naming the vary robot line and
/// item for a robot that is neither a section nor a built-in (with the closest names), or one
/// whose section sets a key that the sweep sets too (naming both lines). `varied` gets, per job,
/// the items that tell it from the others: "(scale = 1, input = a/x.csv)".
void expandSweep(const SweepSection& sweep, const std::map<std::string, RobotSection>& robots,
                 std::vector<BatchJob>& jobs, std::vector<std::string>& varied);

}  // namespace haptictwin::app
