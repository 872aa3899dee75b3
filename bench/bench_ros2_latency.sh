#!/usr/bin/env bash
# The ROS 2 link's latency (docs/ros2.md, "Latency"): haptictwin-node --device ros2 at 1 kHz
# against haptictwin-ros2-peer on this machine, over the loopback configuration in a DDS domain
# of its own. Per target received, the peer measures now - the target's header.stamp, which the
# device sets to the stamp of the newest wrench sample its loop used (CLOCK_REALTIME at both
# ends): sensor sample published -> target received, including the sample's age when the loop
# took it. Prints one row per wrench rate (the UR's 500 Hz, and 1 kHz). Run by hand, not a test.
# Usage: bench/bench_ros2_latency.sh [BIN_DIR (build/bin)] [SECONDS of rendering (30)]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
bin=$(cd "${1:-$here/../build/bin}" && pwd)
seconds=${2:-30}
. "$here/../tests/dds_test_domain.sh"
work=$(mktemp -d /tmp/bench-ros2-latency.XXXXXX)
trap 'rm -rf "$work"' EXIT

echo "haptictwin-node --device ros2 --rate 1000 --duration $seconds against haptictwin-ros2-peer"
echo "(domain $ROS_DOMAIN_ID, $(nproc) CPUs, $(uname -r)); latency = target received - its stamp"
printf '%-34s %8s %10s %10s %10s\n' "wrench publisher" "count" "p50 (us)" "p99 (us)" "max (us)"
for rate in 500 1000; do
  for reliability in best-effort reliable; do
    run="$work/$rate-$reliability"
    mkdir -p "$run"
    "$bin/haptictwin-ros2-peer" --publish-rate "$rate" --wrench-reliability "$reliability" \
      --duration $((seconds + 60)) --report "$run/peer.json" > "$run/peer.log" 2>&1 &
    peer=$!
    if ! "$bin/haptictwin-node" --device ros2 --rate 1000 --duration "$seconds" \
        --output "$run/run.csv" > "$run/node.log" 2>&1; then
      echo "haptictwin-node failed:" >&2
      cat "$run/node.log" >&2
    fi
    wait "$peer" || true  # the report is written either way; a failed check shows in it
    python3 - "$run/peer.json" "$rate Hz, $reliability" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
l = r["latency"]
print(f"{sys.argv[2]:<34} {l['count']:>8} {l.get('p50_us', 0):>10.0f} {l.get('p99_us', 0):>10.0f}"
      f" {l.get('max_us', 0):>10.0f}" + ("" if r["ok"] else "  (a peer check failed)"))
PY
  done
done
