// Running gnuplot (tools/install-deps.sh installs it): the one runner of every plot, either on a
// script file (drawing to the file the script names) or on a script given as text with the
// image captured from gnuplot's standard output (so the caller can publish it atomically).
#pragma once

#include <cstddef>
#include <string>

namespace haptictwin {

/// `s` as the inside of a single-quoted gnuplot string (a ' is written '').
std::string gnuplotQuoted(const std::string& s);

/// Runs `gnuplot <script_path>` (its messages go to our standard output). Returns false with the
/// reason in *why when gnuplot is missing from PATH or fails.
bool runGnuplot(const std::string& script_path, std::string* why);

/// Most bytes read from gnuplot's standard output: a PNG of a few thousand pixels square is a few
/// MB; beyond this the script is not drawing a plot.
inline constexpr std::size_t kMaxGnuplotOutputBytes = 64u << 20;

/// Runs gnuplot on `script` (a temporary file, removed after) and puts its standard output in
/// *output (a script without `set output` draws there). Returns false with the reason in *why
/// (gnuplot missing from PATH, its exit status and first error lines, more than
/// `max_output_bytes` of output); *output is then empty.
bool runGnuplotCapturing(const std::string& script, std::string* output, std::string* why,
                         std::size_t max_output_bytes = kMaxGnuplotOutputBytes);

}  // namespace haptictwin
