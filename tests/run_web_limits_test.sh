#!/usr/bin/env bash
# haptictwin-run serving the browser view under 2,000 idle TCP connections, with a low descriptor
# limit, and a served tree holding symbolic links (issue 14, docs/visual.md "Limits"): the session
# completes and publishes every output (1,100 idle connections used to lose it: "cannot create
# file (Too many open files)"), the connection cap is what the app reports, and a link out of the
# tree is not served while a link inside it is. Loopback only; real time (a few seconds).
# Usage: run_web_limits_test.sh <haptictwin-run> <a URDF, e.g. models/scara.urdf>
set -uo pipefail
RUN=$1
URDF=$2
WORK=$(mktemp -d)
RUN_PID=
cleanup() {
  [ -n "$RUN_PID" ] && kill "$RUN_PID" 2>/dev/null
  rm -rf "$WORK"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; cat "$WORK/err" "$WORK/out" 2>/dev/null | tail -20; exit 1; }

# The app's descriptor limit: small enough that 2,000 connections would exhaust it many times
# over, so only the cap (FDS / 4 connections, docs/visual.md) protects it.
FDS=128
IDLE=2000
CAP=$((FDS / 4))
WEB=$WORK/web
mkdir -p "$WEB/assets"
echo '<!doctype html><title>t</title>' >"$WEB/index.html"
echo 'inside' >"$WEB/assets/inside.txt"
echo 'outside-secret' >"$WORK/secret.txt"
ln -s "$WORK/secret.txt" "$WEB/leak.txt"
ln -s .. "$WEB/up"
ln -s assets/inside.txt "$WEB/link.txt"

# --duration 6 s of real time (a view paces the session): the flood below takes well under that
# on a loaded 2-core machine; the test checks that no output was published before it ended.
# --hold 1: the server keeps accepting for 1 s after the session, so that every connection of
# the flood has been accepted (or refused) when the counters are printed.
(ulimit -n "$FDS" && exec "$RUN" --urdf "$URDF" --plot false --duration 6 --hold 1 \
  --serve 0 \
  --web-dir "$WEB" -o "$WORK/s.csv" --wrench-log "$WORK/s.wrench.csv") \
  >"$WORK/out" 2>"$WORK/err" &
RUN_PID=$!
PORT=
for _ in $(seq 300); do
  PORT=$(sed -n 's|^browser view: http://127.0.0.1:\([0-9]*\)/ (listening on .*)$|\1|p' "$WORK/err")
  [ -n "$PORT" ] && break
  kill -0 "$RUN_PID" 2>/dev/null || fail "haptictwin-run ended before serving"
  sleep 0.1
done
[ -n "$PORT" ] || fail "no browser view URL within 30 s"
# A bare port (--serve 0) listens on the loopback only, never on every interface.
grep -q "^browser view: .* (listening on 127.0.0.1:$PORT)$" "$WORK/err" ||
  fail "--serve PORT does not listen on 127.0.0.1 only: $(grep '^browser view' "$WORK/err")"

# get <path>: the whole HTTP/1.0 response (the server closes after it).
get() {
  local fd
  exec {fd}<>"/dev/tcp/127.0.0.1/$PORT" || return 1
  printf 'GET %s HTTP/1.0\r\n\r\n' "$1" >&"$fd"
  timeout 10 cat <&"$fd"
  exec {fd}>&-
}
get /leak.txt >"$WORK/leak" || fail "GET /leak.txt failed"
head -1 "$WORK/leak" | grep -q " 404 " || fail "a link out of the tree: $(head -1 "$WORK/leak")"
grep -q outside-secret "$WORK/leak" && fail "a link out of the tree was served"
get /up/secret.txt >"$WORK/up" || fail "GET /up/secret.txt failed"
grep -q outside-secret "$WORK/up" && fail "a directory link out of the tree was served"
get /link.txt >"$WORK/link" || fail "GET /link.txt failed"
head -1 "$WORK/link" | grep -q " 200 " || fail "a link inside the tree: $(head -1 "$WORK/link")"
grep -q inside "$WORK/link" || fail "a link inside the tree was not served"

# The flood: idle connections held open (this shell's own limit raised for them) until the app
# has finished.
if ! ulimit -n $((IDLE + 64)) 2>/dev/null; then
  echo "web limits skipped: the hard descriptor limit $(ulimit -Hn) is below $((IDLE + 64))"
  exit 0
fi
FDLIST=()
for _ in $(seq "$IDLE"); do
  exec {fd}<>"/dev/tcp/127.0.0.1/$PORT" || fail "connection ${#FDLIST[@]} could not connect"
  FDLIST+=("$fd")
done
# The outputs are published when the session ends: none yet means the flood came during it.
[ -e "$WORK/s.csv" ] && fail "the session had ended before the flood was in place"
wait "$RUN_PID"
rc=$?
RUN_PID=
for fd in "${FDLIST[@]}"; do exec {fd}>&-; done
[ "$rc" = 0 ] || fail "haptictwin-run exited $rc under $IDLE idle connections"
for f in s.csv s.json s.wrench.csv; do
  [ -s "$WORK/$f" ] || fail "$f was not written"
done
ls -A "$WORK" | grep -q haptictwin-partial && fail "staging files left behind"
# Under --serve the steps' allocations are counted on the stepping thread (the server's threads
# apart): a number, never absent (it was before issue 22).
grep -qE '"allocations_per_step": 0(\.0)?,' "$WORK/s.json" ||
  fail "allocations_per_step under --serve: $(grep allocations "$WORK/s.json")"
# Every idle connection above the cap was refused (the symlink requests had closed by then).
grep -qF "browser    at most $CAP connections: $((IDLE - CAP)) refused at the cap" "$WORK/out" ||
  fail "the cap's counters: $(grep '^browser' "$WORK/out")"
grep -qF "2 paths outside the served tree refused" "$WORK/out" ||
  fail "the refused paths: $(grep '^browser' "$WORK/out")"
echo "web limits ok"
