// The session options several tools share (option_table.hpp): one entry per key and meaning, so
// `key-file` and `realtime` read the same in haptictwin-node and haptictwin-device-sim, and `dt`
// the same in haptictwin-run, the closed-loop apps and the batch job. `duration` has two
// meanings, so two entries whose help says which (docs/limits.md): a scripted session's simulated
// duration (> 0; haptictwin-run, the closed loop) and a served session's (0: until a signal;
// the node and the device process).
#pragma once

#include <string>

#include "app_options.hpp"
#include "haptictwin/node/packet_auth.hpp"
#include "option_table.hpp"

namespace haptictwin::app {

/// --key-file: the pre-shared key both ends of the UDP link need (docs/protocol.md).
template <class S>
OptionEntry<S> keyFileEntry(std::string S::*m, const char* member) {
  return pathOrNameEntry<S>(
      "key-file", m, member,
      (std::string("pre-shared key file (hex, mode 600; make one with ") + kMakeKeyCommand +
       "): authenticate every datagram; the other end of the link needs the "
       "same (docs/protocol.md)")
          .c_str());
}

/// --realtime true|false: ask for SCHED_FIFO and mlockall (a warning when refused).
template <class S>
OptionEntry<S> realtimeEntry(bool S::*m, const char* member) {
  return boolEntry<S>("realtime", m, member,
                      "ask for SCHED_FIFO and mlockall (a warning when refused)");
}

/// --duration of a served session (s; the node, the device process): 0 runs until SIGINT or
/// SIGTERM. `what` follows "stop after this long" ("" or " of twin time: ...").
template <class S>
OptionEntry<S> servedDurationEntry(double S::*m, const char* member, const char* what) {
  return numberEntry<S>(
      "duration", m, member, "s",
      (std::string("stop after this long") + what + "; 0: run until SIGINT or SIGTERM").c_str());
}

/// --duration of a scripted session (s; haptictwin-run, the closed loop): simulated, > 0
/// (sessionDurationProblem; no range: the served duration's is not its).
template <class S>
OptionEntry<S> sessionDurationEntry(double S::*m, const char* member, const char* help) {
  OptionEntry<S> e = numberEntry<S>("duration", m, member, "s", help);
  e.range = nullptr;
  e.set = [m](S& s, const std::string& t) {
    const double v = parseNumberOption(t, nullptr);
    const std::string problem = sessionDurationProblem(v);
    if (!problem.empty()) throw std::invalid_argument(problem);
    s.*m = v;
  };
  return e;
}

/// --rate: a real-time loop's rate (Hz; the node, haptictwin-device-sim), one range; `what`
/// says what one cycle does in that tool.
template <class S>
OptionEntry<S> rateEntry(double S::*m, const char* member, const char* what) {
  return numberEntry<S>("rate", m, member, "Hz", (std::string("loop rate; ") + what).c_str());
}

/// --dt: the control period, one twin step (s).
template <class S>
OptionEntry<S> dtEntry(double S::*m, const char* member) {
  return numberEntry<S>("dt", m, member, "s", "control period, one twin step");
}

}  // namespace haptictwin::app
