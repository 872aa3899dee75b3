#!/usr/bin/env bash
# The desktop view under a virtual X display: runs haptictwin-run --visualize with a push that
# holds the Panda on joint limits, takes a screenshot of the display while it runs, and checks
# that the twin is drawn, with the red limit highlight and the green wrench arrow (measured
# here: 116 colours, 868 red and 244 green pixels; the thresholds are a third of that).
# Usage: desktop_view_test.sh <haptictwin-run> <screenshot_check> <artifact.png>
set -euo pipefail
RUN=$1 CHECK=$2 PNG=$3
WORK=$(mktemp -d)
trap 'kill $XVFB_PID $APP_PID 2>/dev/null || true; rm -rf "$WORK"' EXIT
# A display number nobody uses.
for d in $(seq 90 140); do [ -e "/tmp/.X11-unix/X$d" ] || [ -e "/tmp/.X$d-lock" ] || break; done
Xvfb ":$d" -screen 0 1024x768x24 -nolisten tcp >"$WORK/xvfb.log" 2>&1 &
XVFB_PID=$!
for _ in $(seq 50); do [ -e "/tmp/.X11-unix/X$d" ] && break; sleep 0.1; done
export DISPLAY=":$d"
"$RUN" --visualize --model panda --profile push --push 40,0,-40,0,3,0 --duration 8 \
  --plot false --output "$WORK/run.csv" >"$WORK/run.log" 2>&1 &
APP_PID=$!
sleep 5   # the push has held joints on their limits since about 1.5 s
xwd -root -silent -display ":$d" | xwdtopnm 2>/dev/null | pamdepth 255 2>/dev/null >"$WORK/shot.ppm"
mkdir -p "$(dirname "$PNG")"
pnmtopng "$WORK/shot.ppm" >"$PNG" 2>/dev/null
wait $APP_PID || { cat "$WORK/run.log"; exit 1; }
"$CHECK" "$WORK/shot.ppm" 60 300 60
echo "screenshot: $PNG"
