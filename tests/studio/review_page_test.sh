#!/bin/bash
# The analysts' review page end to end: a simulated take ingested, aligned and proposed, `swh
# studio` serving it, an analyst reviewing it with the keyboard in headless Chromium
# (web/test/studio.test.mjs), and the catalog holding exactly their decisions, in order; then
# two analysts at once, a conflict both pages show and one settles, and the studio stopped and
# started again mid-review without a decision lost (web/test/studio_two_analysts.test.mjs).
#   tests/studio/review_page_test.sh BUILD_DIR
set -euo pipefail
source "$(dirname "$0")/studio_test_setup.sh" "$1"
"$swh" session create day1 --grammar "$grammar" --mocap-origin 00:00:00:00 >/dev/null
"$swh" ingest "$work/sim/S01_L001_T01" --session day1 >/dev/null
"$swh" align --session day1 >/dev/null
"$swh" propose --session day1 >/dev/null
"$swh" studio -s day1 --port 0 --token-file "$work/token" > "$work/studio.txt" &
studio=$!
pids+=("$studio")
for _ in $(seq 1 100); do
  grep -q "take/L001_T01" "$work/studio.txt" 2>/dev/null && break
  sleep 0.1
done
address=$(grep -o 'http://[^ ]*/take/L001_T01' "$work/studio.txt" | head -1)
[ -n "$address" ] || { echo "swh studio did not start:"; cat "$work/studio.txt"; exit 1; }
node "$root/web/test/studio.test.mjs" "$address" ana "$work/store/catalog.sqlite"

# The studio restarted on the same port when the browser test asks (by writing the file), the
# file removed once it listens again.
port=$(sed -E 's|http://[^:]+:([0-9]+)/.*|\1|' <<<"$address")
restart="$work/restart"
(
  for _ in $(seq 1 600); do
    if [ -f "$restart" ]; then
      kill "$studio"
      wait "$studio" 2>/dev/null || true
      sleep 1
      "$swh" studio -s day1 --port "$port" --token-file "$work/token" > "$work/studio2.txt" &
      echo $! > "$work/studio2.pid"
      for _ in $(seq 1 100); do
        grep -q "take/L001_T01" "$work/studio2.txt" 2>/dev/null && break
        sleep 0.1
      done
      rm -f "$restart"
      exit 0
    fi
    sleep 0.1
  done
) &
watcher=$!
node "$root/web/test/studio_two_analysts.test.mjs" "$address" --restart-file "$restart"
wait "$watcher"
