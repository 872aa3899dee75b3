// The one parse of every tool's options (haptictwin-run, the closed-loop apps, the node, batch,
// device-sim): the command line, then config files (key = value lines, key_value_lines.hpp),
// stored into one variables_map (the first layer stored wins: command line, --config, built-in
// scenario) and notified with each error naming where its value came from.
//
// Long options must be spelled in full: Boost's default style would take "--dur" for
// "--duration" (a guess), so a typo could silently set another option. An unknown option or key
// is refused naming the closest ones (closest_names.hpp).
#pragma once

#include <boost/program_options.hpp>
#include <cstdint>
#include <functional>
#include <istream>
#include <map>
#include <stdexcept>
#include <string>

namespace haptictwin::app {

/// An error in what the user typed: an option, a config key or an option's value. The tools
/// end its message with " (see --help)" (describeFailure).
class CommandLineError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The message a tool prints after "<tool>: " for `e`: a command-line error (CommandLineError,
/// or a Boost.Program_options error) ends with " (see --help)"; any other error (a URDF, a
/// socket, a file) keeps its own text.
std::string describeFailure(const std::exception& e);

/// Runs `check`, a check of the parsed options (a value against another, a duration against
/// the rate), rethrowing what it refuses (std::invalid_argument, ParameterError) as a
/// CommandLineError, so that the tool points to --help.
void checkOptions(const std::function<void()>& check);

/// Where a stored option's value came from: its layer (0: the command line, then each config
/// in store order) and, for a config, "session.ini:3: key = value" (empty on the command line).
struct OptionOrigin {
  int layer = 0;
  std::string where;
};
using OptionOrigins = std::map<std::string, OptionOrigin>;

/// Stores argv (after argv[0]) into `vm`, options spelled in full (no abbreviation). Throws
/// CommandLineError "unrecognised option '--duraton'; did you mean '--duration'?" or Boost's
/// own message (a missing value, a value for a switch). Records each option given at layer 0.
/// `positional` (optional) names the options that bare words fill (haptictwin-program's input).
void parseCommandLine(
    int argc, const char* const* argv, const boost::program_options::options_description& desc,
    boost::program_options::variables_map& vm, OptionOrigins& origins,
    const boost::program_options::positional_options_description* positional = nullptr);
void parseCommandLine(int argc, const char* const* argv,
                      const boost::program_options::options_description& desc,
                      boost::program_options::variables_map& vm);

/// Most lines of a config file (each at most kMaxKeyValueLineBytes).
inline constexpr std::uint64_t kMaxConfigLines = 100'000;

/// Stores the key = value lines of `in` (a config file named `source` in messages) into `vm`
/// at `layer`, below what vm already holds: a key stored before keeps its value. Every key is
/// an option of `desc` (its long name). Throws CommandLineError naming source:line for an
/// unknown key (with the closest ones), a [section], a value the option's type refuses, a key
/// given twice (except a repeatable one, such as waypoint: both lines are named), or a comment
/// after a path or a name (refuseCommentAfterText); std::runtime_error for the reader's bounds.
void storeConfig(std::istream& in, const std::string& source, int layer,
                 const boost::program_options::options_description& desc,
                 boost::program_options::variables_map& vm, OptionOrigins& origins);

/// Opens `path` as a --config file (refusing a directory or a device, naming it) and stores it
/// as above.
void storeConfigFile(const std::string& path, int layer,
                     const boost::program_options::options_description& desc,
                     boost::program_options::variables_map& vm, OptionOrigins& origins);

/// po::notify(vm), each value's error (std::invalid_argument from an option's notifier, which
/// names "--key") rethrown as a CommandLineError that names where the value came from:
/// "session.ini:2: duration = -1: ..." for a config line, unchanged for the command line.
void notifyOptions(const boost::program_options::options_description& desc,
                   boost::program_options::variables_map& vm, const OptionOrigins& origins);

}  // namespace haptictwin::app
