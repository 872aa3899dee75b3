#!/usr/bin/env bash
# The browser view in headless Chromium: starts haptictwin-run --serve on a free port with the
# tour profile (the twin keeps moving), and runs web/tests/view-test.mjs (playwright-core with
# Debian's chromium) on the page: robot drawn, one panel row per joint, the panel follows the
# twin while it moves and ends on exactly the twin's final state as the app recorded it. The screenshot is kept as an artifact.
# Usage: browser_view_test.sh <haptictwin-run> <web dir> <artifact.png>
set -euo pipefail
. "$(dirname "$0")/view_test_support.sh"
RUN=$1 WEB=$2 PNG=$3
WORK=$(mktemp -d)
trap 'kill $APP_PID 2>/dev/null || true; rm -rf "$WORK"' EXIT
# 20 s of session, then the app writes its CSV and keeps serving the final state for 60 s: the
# page's final joint values are compared with the app's own last CSV row.
"$RUN" --serve 127.0.0.1:0 --model panda --profile tour --duration 20 --hold 60 --plot false \
  --output "$WORK/run.csv" >"$WORK/run.log" 2>&1 &
APP_PID=$!
URL=$(wait_for_url "$WORK/run.log" $APP_PID)
mkdir -p "$(dirname "$PNG")"
node "$WEB/tests/view-test.mjs" "$URL" "$PNG" "$WORK/run.csv"
