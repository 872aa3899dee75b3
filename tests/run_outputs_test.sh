#!/usr/bin/env bash
# haptictwin-run's outputs and durations (issue 13, docs/limits.md): a bad -o fails before the
# session (its banner, printed just before the first step, never appears), a symbolic link at -o
# is refused and kept, a huge --duration is refused naming the limit, and a --dt beyond the
# twin's stable time step exits 2 before the session and publishes nothing.
# Usage: run_outputs_test.sh <haptictwin-run>
set -uo pipefail
RUN=$1
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*"; cat "$WORK/err"; exit 1; }
# expect <needle> <args...>: exit code 2, the needle on stderr, no session started.
expect() {
  local needle=$1; shift
  "$RUN" --plot false "$@" >"$WORK/out" 2>"$WORK/err"
  local rc=$?
  [ "$rc" = 2 ] || fail "exit $rc for $*"
  grep -qF -- "$needle" "$WORK/err" || fail "'$needle' not in the message for $*"
}
expect "/nonexistent-dir/x.csv: cannot create file" --duration 30 -o /nonexistent-dir/x.csv
grep -q "steps of" "$WORK/err" && fail "the session ran before -o was checked"
echo kept >"$WORK/kept.csv"
ln -s "$WORK/kept.csv" "$WORK/link.csv"
expect "refusing to write the output over a symbolic link" --duration 1 -o "$WORK/link.csv"
[ -L "$WORK/link.csv" ] && [ "$(cat "$WORK/kept.csv")" = kept ] || fail "the symlink was replaced"
expect "more than the limit of 100000000 steps" --duration 4.3e14 -o "$WORK/big.csv"
expect "is not a control period" --dt 1e-300 -o "$WORK/tiny.csv"
expect "are the same file" --duration 1 -o "$WORK/a.csv" --summary "$WORK/a.csv"
# I_other = 1e-5 kg m^2 at 1 kHz diverged before issue 13: refused at start now
# (Twin::checkTimeStep, docs/twin-parameters.md).
expect "exceeds the stable time step" --duration 2 --I-other 1e-5 -o "$WORK/diverged.csv"
[ -e "$WORK/diverged.csv" ] || [ -e "$WORK/diverged.json" ] && fail "a failed session published"
ls -A "$WORK" | grep -q haptictwin-partial && fail "staging files left behind"
echo "run outputs ok"
