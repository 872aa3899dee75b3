#!/usr/bin/env bash
# haptictwin-device-sim's numeric options (issue 13, docs/limits.md): negative, non-finite, huge
# and wrapped values are refused before the socket opens, naming the option, the value and the
# range (the probabilities were refused without naming either; -1 wrapped into the seed).
# Usage: device_sim_options_test.sh <haptictwin-device-sim>
set -uo pipefail
SIM=$1
ERR=$(mktemp)
trap 'rm -f "$ERR"' EXIT
fail() { echo "FAIL: $*"; cat "$ERR"; exit 1; }
# expect <needle> <args...>: exit code 2 and the needle on stderr, nothing served.
expect() {
  local needle=$1; shift
  timeout 20 "$SIM" --realtime false --listen 127.0.0.1:0 "$@" >/dev/null 2>"$ERR"
  local rc=$?
  [ "$rc" = 2 ] || fail "exit $rc for $*"
  grep -qF -- "$needle" "$ERR" || fail "'$needle' not in the message for $*"
}
expect "--rate: 1e+300 Hz is outside the accepted range [1, 10000] Hz" --rate 1e300
expect "--rate: 'nan' is not a finite number" --rate nan
expect "--duration: -1 s is outside the accepted range [0, 604800] s" --duration -1
expect "--setpoint-timeout: 0 s is outside the accepted range (0, 60] s" --setpoint-timeout 0
expect "--loss: 1.5 is outside the accepted range [0, 1]" --loss 1.5
expect "--duplicate: 'nan' is not a finite number" --duplicate nan
expect "--reorder: -0.1 is outside the accepted range [0, 1]" --reorder -0.1
expect "--malformed: 'inf' is not a finite number" --malformed inf
expect "--outage-at: 'nan' is not a finite number" --outage-at nan
expect "--outage-for: -1 s is outside the accepted range" --outage-for -1
expect "--fault-seed: '-1' is not a whole number (accepted: [0, 4294967295])" --fault-seed -1
expect "--session-timeout: 0 s is outside the accepted range (0, 3600] s" --session-timeout 0
expect "--restart-at: 'nan' is not a finite number" --restart-at nan
expect "--robot-delay: 2000 ms is outside the accepted range [0, 1000] ms" --robot-delay 2000
# The hand's options come from the same tables as the closed-loop apps' and the node's.
expect "--max-hand-force: 'x0' is not a finite number" --max-hand-force x0
expect "--max-hand-force: 0 N is outside the accepted range (0, 1e+06] N" --max-hand-force 0
expect "--release: -1 s is negative: give a time >= 0 s, never, or a percentage" --release -1
expect "--release 80%: a percentage of the duration needs a --duration" --release 80%
# A key file others may read is refused, saying how to fix it (docs/protocol.md, "Key").
KEY=$(mktemp)
trap 'rm -f "$ERR" "$KEY"' EXIT
echo 00112233445566778899aabbccddeeff > "$KEY"
chmod 644 "$KEY"
expect "run: chmod 600 $KEY" --key-file "$KEY"
# One parse for every tool (command_line.hpp): a typo or an abbreviation names the option meant,
# and a command-line error points to --help.
expect "unrecognised option '--lisen'; did you mean '--listen'? (see --help)" --lisen x
expect "unrecognised option '--dur'; did you mean '--duration'? (see --help)" --dur 1
timeout 20 "$SIM" --realtime false --listen nohost >/dev/null 2>"$ERR"
[ $? = 2 ] || fail "--listen nohost did not exit 2"
grep -qF -- "--listen: expected HOST:PORT with a port in 0..65535, got 'nohost' (see --help)" "$ERR" ||
  fail "--listen nohost: $(cat "$ERR")"
# Loopback unless another address is given (issue 14): the default is the loopback address.
HELP=$("$SIM" --help)
grep -qF -- "--listen arg (=127.0.0.1:47000)" <<<"$HELP" || fail "--listen's default is not 127.0.0.1:47000"
echo "device sim options ok"
