# Sourced by the view tests (browser_view_test.sh, view_contact_test.sh).
# wait_for_url LOG PID: prints the URL of the first "browser view: URL ..." line of LOG, waiting
# up to 10 s for it; fails (printing LOG) when PID ends first or no URL comes.
wait_for_url() {
  local log=$1 pid=$2 url=""
  for _ in $(seq 100); do
    url=$(sed -n 's/^browser view: \(http[^ ]*\).*$/\1/p' "$log" | head -n 1)
    [ -n "$url" ] && break
    kill -0 "$pid" 2>/dev/null || { cat "$log" >&2; return 1; }
    sleep 0.1
  done
  [ -n "$url" ] || { echo "no URL in $log" >&2; cat "$log" >&2; return 1; }
  echo "$url"
}
