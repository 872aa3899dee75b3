#!/usr/bin/env bash
# haptictwin-batch on a terminal (issue 13 review, R1): colliding outputs are refused with exit 2
# and the message, not std::terminate from the progress thread; a job name with control bytes is
# shown escaped in the progress line and the summary, never raw to the terminal.
# Usage: batch_tty_test.sh <haptictwin-batch>   (needs `script`, from bsdutils)
set -uo pipefail
BATCH=$1
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*"; cat "$WORK/err"; exit 1; }
command -v script >/dev/null || { echo "FAIL: script (bsdutils) is missing"; exit 1; }
printf 'time_s,f_F_H_x,f_F_H_y,f_F_H_z,m_F_H_x,m_F_H_y,m_F_H_z\n0,0,0,0,0,0,0\n0.01,0,0,0,0,0,0\n' >"$WORK/log.csv"
cat >"$WORK/coll.ini" <<INI
[a]
model = panda
input = $WORK/log.csv
output = $WORK/same.csv
[b]
model = panda
input = $WORK/log.csv
output = $WORK/same.csv
INI
# Under a pseudo-terminal stderr is a tty, so the progress thread runs. timeout: a spinning
# thread would otherwise hang ctest until its own timeout.
timeout 30 script -qec "'$BATCH' --manifest '$WORK/coll.ini'; echo \"rc=\$?\"" /dev/null \
  >"$WORK/err" 2>&1
grep -q "rc=2" "$WORK/err" || fail "colliding outputs on a terminal did not exit 2"
grep -qF "are the same file" "$WORK/err" || fail "the collision message is missing"
grep -q "terminate" "$WORK/err" && fail "std::terminate on a terminal"
[ -e "$WORK/same.csv" ] && fail "a colliding job wrote its output"
# A name with an escape sequence: shown escaped in the summary (and on the terminal's progress).
printf '[x\033[2Jy]\nmodel = panda\ninput = %s/log.csv\noutput = %s/esc.csv\n' "$WORK" "$WORK" \
  >"$WORK/esc.ini"
"$BATCH" --manifest "$WORK/esc.ini" >"$WORK/err" 2>&1 || fail "the escaped-name job failed"
grep -qF $'\033[2J' "$WORK/err" && fail "a job name was printed raw"
grep -qF 'x\x1b[2Jy' "$WORK/err" || fail "the job name is not shown escaped"
# Its flags go through the one parse (command_line.hpp): an error names the option as typed and
# points to --help.
batch_error() {
  local needle=$1; shift
  "$BATCH" "$@" >"$WORK/err" 2>&1
  local rc=$?
  [ "$rc" = 2 ] || fail "exit $rc for $*"
  grep -qF -- "$needle" "$WORK/err" || fail "'$needle' not in the message for $*"
}
batch_error "unrecognised option '--modle'; did you mean '--model'? (see --help)" --modle panda
batch_error "--dt: dt = 0 s is not a control period" --input "$WORK/log.csv" --output "$WORK/o.csv" --dt 0
grep -qF "(see --help)" "$WORK/err" || fail "--dt 0 does not point to --help"
batch_error "--kind: 'target' (known: wrench-log, target-path); did you mean 'target-path'? (see --help)" \
  --input "$WORK/log.csv" --output "$WORK/o.csv" --kind target
echo "batch tty ok"
