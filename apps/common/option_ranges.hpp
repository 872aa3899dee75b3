// The accepted ranges of the apps' numeric options, defined once: the command-line and config
// options (withRange, countOption) and the batch job keys (setJobOption) check the same table.
// Boost.Program_options alone reads "nan", "inf", "-1" and 1e300 into a double and wraps "-1"
// into an unsigned as 4294967295; here each is refused naming the option, the value and the
// range. Bounds are listed in docs/limits.md.
#pragma once

#include <boost/program_options.hpp>
#include <string>

#include "haptictwin/io/number_text.hpp"
#include "haptictwin/util/step_count.hpp"

namespace haptictwin::app {

/// [min, max] (min excluded when `min_open`) in `unit`; every accepted value is finite. With
/// `zero_means_default`, 0 is accepted too (e.g. --scale 0: the model's recommendation).
struct OptionRange {
  double min = 0.0, max = 0.0;
  bool min_open = false;
  bool zero_means_default = false;
  const char* unit = "";
};

/// "(0, 1e+06] kg": the range as messages and docs show it.
std::string describeRange(const OptionRange& range);

/// The range of a numeric option by its name without "--" ("m-main"), or nullptr when the
/// option has none in the table.
const OptionRange* findOptionRange(const std::string& option);

/// Throws std::invalid_argument "V <unit> is outside the accepted range [min, max] <unit>" (or
/// "... is not a finite number ...") unless `range` accepts `value`.
void checkInRange(const OptionRange& range, double value);

/// checkInRange with the table's range of `option`, the message prefixed "--option: ". Throws
/// std::logic_error when the table has no range for it (a programming error).
void checkOptionValue(const std::string& option, double value);

/// A whole number in [min, max], written as decimal digits only: "-1", "+3", "1.5", "1e3",
/// "4x" and values above max are refused. Throws std::invalid_argument naming `--option` (an
/// empty `option`: the caller prefixes the message with where the value came from).
unsigned long long parseCount(const std::string& option, const std::string& text,
                              unsigned long long min, unsigned long long max);

/// An option read as text and parsed strictly by parseCount into `target` (an integer type that
/// holds [min, max]) at notify, so that "-1" is refused instead of wrapping; the default is
/// target's current value.
template <class T>
boost::program_options::typed_value<std::string>* countOption(T& target, const std::string& option,
                                                              unsigned long long min,
                                                              unsigned long long max) {
  return boost::program_options::value<std::string>()
      ->default_value(std::to_string(target))
      ->notifier([&target, option, min, max](const std::string& text) {
        target = static_cast<T>(parseCount(option, text, min, max));
      });
}

/// "i/N" of a shard (0 <= i < N <= kMaxShards), both strict whole numbers. Throws
/// std::invalid_argument naming --shard.
struct Shard {
  unsigned index = 0, count = 1;
};
inline constexpr unsigned kMaxShards = 1'000'000;
Shard parseShard(const std::string& text);

/// Most worker threads of haptictwin-batch (jobs are CPU-bound; more threads than this only
/// cost memory, 8 MB of stack each).
inline constexpr unsigned kMaxThreads = 1024;

}  // namespace haptictwin::app
