#!/usr/bin/env bash
# The views with a scene and a body in contact, on view_contact_demo (the Panda's tool on a
# table, the contact bits set by the demo):
#   browser: view_contact_demo --serve with contact switching every 4 s; web/tests/contact-test.mjs
#            checks in headless Chromium that the scene is drawn, that the body in contact glows
#            magenta and that its colours come back when the contact ends.
#   desktop: view_contact_demo --visualize under Xvfb, always in contact; a screenshot must show
#            the magenta body and the brown table (screenshot_check; thresholds in the call).
# Usage: view_contact_test.sh browser <view_contact_demo> <web dir> <artifact.png>
#        view_contact_test.sh desktop <view_contact_demo> <screenshot_check> <artifact.png>
set -euo pipefail
. "$(dirname "$0")/view_test_support.sh"
MODE=$1 DEMO=$2
WORK=$(mktemp -d)
APP_PID="" XVFB_PID=""
trap 'kill $APP_PID $XVFB_PID 2>/dev/null || true; rm -rf "$WORK"' EXIT
case "$MODE" in
browser)
  WEB=$3 PNG=$4
  "$DEMO" --serve 127.0.0.1:0 --web-dir "$WEB/dist" --period 4 --seconds 150 \
    >"$WORK/demo.log" 2>&1 &
  APP_PID=$!
  URL=$(wait_for_url "$WORK/demo.log" $APP_PID)
  mkdir -p "$(dirname "$PNG")"
  node "$WEB/tests/contact-test.mjs" "$URL" "$PNG"
  ;;
desktop)
  CHECK=$3 PNG=$4
  for d in $(seq 141 190); do [ -e "/tmp/.X11-unix/X$d" ] || [ -e "/tmp/.X$d-lock" ] || break; done
  Xvfb ":$d" -screen 0 1024x768x24 -nolisten tcp >"$WORK/xvfb.log" 2>&1 &
  XVFB_PID=$!
  for _ in $(seq 50); do [ -e "/tmp/.X11-unix/X$d" ] && break; sleep 0.1; done
  export DISPLAY=":$d"
  "$DEMO" --visualize --seconds 6 >"$WORK/demo.log" 2>&1 &
  APP_PID=$!
  sleep 4
  xwd -root -silent -display ":$d" | xwdtopnm 2>/dev/null | pamdepth 255 2>/dev/null >"$WORK/shot.ppm"
  mkdir -p "$(dirname "$PNG")"
  pnmtopng "$WORK/shot.ppm" >"$PNG" 2>/dev/null
  wait $APP_PID || { cat "$WORK/demo.log"; exit 1; }
  # No joint at a limit and no wrench: 0 red, 0 green needed. Measured at 1024x768: 83 colours,
  # 540 magenta and 14906 brown pixels; the thresholds are a third of that.
  "$CHECK" "$WORK/shot.ppm" 60 0 0 180 5000
  echo "screenshot: $PNG"
  ;;
*)
  echo "usage: view_contact_test.sh browser|desktop ..." >&2
  exit 2
  ;;
esac
