#!/usr/bin/env bash
# haptictwin-run's outputs and durations (issues 13, 14; docs/limits.md): a bad -o or --wrench-log
# fails before the session (its banner, printed just before the first step, never appears), a symbolic link at -o
# is refused and kept, a huge --duration is refused naming the limit, a --dt beyond the twin's
# stable time step exits 2 before the session and publishes nothing; its own numeric options
# are range-checked.
# Usage: run_outputs_test.sh <haptictwin-run> <a URDF, e.g. models/scara.urdf>
set -uo pipefail
RUN=$1
URDF=$2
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
# A missing directory is created (issue 22); one that cannot be (under a regular file) fails
# before the session, naming the output, the directory and the reason.
printf 'a file\n' >"$WORK/file"
expect "$WORK/file/x.csv: cannot create its directory $WORK/file (Not a directory)" \
  --duration 30 -o "$WORK/file/x.csv"
grep -q "steps of" "$WORK/err" && fail "the session ran before -o was checked"
# Every output is staged at start, --wrench-log too (issue 14: it was created at the end, where
# a descriptor shortage lost the whole session).
expect "$WORK/file/w.csv: cannot create its directory" --duration 30 -o "$WORK/w.csv" \
  --wrench-log "$WORK/file/w.csv"
grep -q "steps of" "$WORK/err" && fail "the session ran before --wrench-log was staged"
# A path with control bytes is echoed escaped, not raw to the terminal.
expect "'$WORK/file/\\x1b[2J.csv': cannot create its directory" --duration 1 \
  -o "$WORK/file/"$'\x1b[2J.csv'
"$RUN" --plot false --duration 0.01 -o "$WORK/new/dir/x.csv" --wrench-log "$WORK/new/w/w.csv" \
  >"$WORK/out" 2>"$WORK/err" || fail "missing output directories were not created"
[ -f "$WORK/new/dir/x.csv" ] && [ -f "$WORK/new/dir/x.json" ] && [ -f "$WORK/new/w/w.csv" ] ||
  fail "the outputs are not in the created directories"
# A run the twin refuses (a URDF that is not there, a --dt beyond its stable step, a --q0 outside
# the limits) creates no directory: they are created only once every check passed.
for refused in "--urdf $WORK/nope.urdf" "--dt 0.05" "--q0 9,9,9,9,9,9,9"; do
  # shellcheck disable=SC2086  # each case is an option and its value
  expect "" $refused -o "$WORK/refused/x.csv"
  [ -e "$WORK/refused" ] && fail "$refused left the directory of its -o behind"
done
echo kept >"$WORK/kept.csv"
ln -s "$WORK/kept.csv" "$WORK/link.csv"
expect "refusing to write the output over a symbolic link" --duration 1 -o "$WORK/link.csv"
[ -L "$WORK/link.csv" ] && [ "$(cat "$WORK/kept.csv")" = kept ] || fail "the symlink was replaced"
expect "more than the limit of 100000000 steps" --duration 4.3e14 -o "$WORK/big.csv"
expect "is not a control period" --dt 1e-300 -o "$WORK/tiny.csv"
expect "are the same file" --duration 1 -o "$WORK/a.csv" --summary "$WORK/a.csv"
# Its own numeric options and --config are refused naming the option, the value and the range
# (-o into $WORK: a regression that runs the session must not write into the working directory).
O=(-o "$WORK/opt.csv")
expect "--record-every: '-1' is not a whole number (accepted: [1, 100000000])" --record-every -1 "${O[@]}"
expect "--record-every: '0' is outside the accepted range" --record-every 0 "${O[@]}"
expect "--force-amplitude: 'nan' is not a finite number" --force-amplitude nan "${O[@]}"
expect "--moment-amplitude: -2 N m is outside the accepted range [0, 1e+06] N m" \
  --moment-amplitude -2 "${O[@]}"
expect "--push: 1e+300 N or N m is outside the accepted range" --profile push --push 0,0,1e300,0,0,0 "${O[@]}"
expect "--profile: 'p\\x01' (known: tour, push, zero) (see --help)" --profile $'p\x01' "${O[@]}"
expect "--release: 'nan' is not a finite number" --release nan "${O[@]}"
expect "--release: -1 s is negative: give a time >= 0 s, never, or a percentage of the duration such as 80%" --release -1 "${O[@]}"
expect "--hold: 1e+300 s is outside the accepted range [0, 86400] s" --hold 1e300 "${O[@]}"
expect "--duration: 'nan' is not a finite number" --duration nan "${O[@]}"
expect "--duration: 0 s: must be > 0 s" --duration 0 "${O[@]}"
expect "is a directory, not a file" --config "$WORK" "${O[@]}"
printf 'record-every = -1\n' >"$WORK/bad.ini"
expect "bad.ini:1: record-every = -1: '-1' is not a whole number" --config "$WORK/bad.ini" "${O[@]}"
grep -q "steps of" "$WORK/err" && fail "a session ran with a refused option"
# I_other = 1e-5 kg m^2 at 1 kHz diverged before issue 13: refused at start now
# (Twin::checkTimeStep, docs/twin-parameters.md).
expect "exceeds the stable time step" --duration 2 --I-other 1e-5 -o "$WORK/diverged.csv"
[ -e "$WORK/diverged.csv" ] || [ -e "$WORK/diverged.json" ] && fail "a failed session published"
ls -A "$WORK" | grep -q haptictwin-partial && fail "staging files left behind"
# A --wrench-log that haptictwin-batch could not replay (more rows than its reader takes) is
# refused at start, naming both bounds' terms (the recording alone would be accepted).
expect "is 4001000 rows, more than the 4000000 data rows a wrench log may have" \
  --duration 4001 --record-every 10 --wrench-log "$WORK/long_wrench.csv" -o "$WORK/long.csv"
grep -q "steps of" "$WORK/err" && fail "the session ran with a wrench log batch cannot read"
# An output that is an input under another name: -o the file a --urdf symlink points to, a hard
# link to the URDF, the --config file. Each refused before the session, the input kept.
cp "$URDF" "$WORK/robot.urdf"
ln -s "$WORK/robot.urdf" "$WORK/link.urdf"
ln "$WORK/robot.urdf" "$WORK/hard.urdf"
expect "is the URDF (--urdf" --duration 1 --urdf "$WORK/link.urdf" -o "$WORK/robot.urdf"
expect "is the URDF (--urdf" --duration 1 --urdf "$WORK/robot.urdf" -o "$WORK/hard.urdf"
cmp -s "$URDF" "$WORK/robot.urdf" || fail "the URDF was overwritten"
printf 'duration = 1\n' >"$WORK/run.ini"
expect "is the config file (--config" --config "$WORK/run.ini" -o "$WORK/run.ini"
[ "$(cat "$WORK/run.ini")" = "duration = 1" ] || fail "the config file was overwritten"
# A session writes its steps' allocations, as a number, and prints the heap line.
"$RUN" --plot false --urdf "$URDF" --duration 0.2 -o "$WORK/ok.csv" >"$WORK/out" 2>"$WORK/err" ||
  fail "a 0.2 s session failed"
grep -qE '"allocations_per_step": 0(\.0)?,' "$WORK/ok.json" ||
  fail "allocations_per_step: $(grep allocations "$WORK/ok.json")"
grep -qF "heap       0 heap allocations per step" "$WORK/out" || fail "no heap line"
echo "run outputs ok"
