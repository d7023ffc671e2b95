#!/bin/bash
# The operator's page end to end, and the studio's token on an address other than 127.0.0.1: a
# session with a drop folder, swh-ingestd watching it and `swh studio` serving it; a simulated
# take copied into the drop folder; the page in headless Chromium shows the take within a second
# of swh-ingestd storing it (web/test/studio_operator.test.mjs). A second studio on 127.0.0.2
# refuses every request without its token, and serves nothing outside the session with it.
#   tests/studio/operator_page_test.sh BUILD_DIR
set -euo pipefail
source "$(dirname "$0")/studio_test_setup.sh" "$1"
ingestd="$build/apps/swh-ingestd"
mkdir -p "$work/drop"
"$swh" session create day1 --grammar "$grammar" --mocap-origin 00:00:00:00 \
  --drop-folder "$work/drop" >/dev/null

# Each studio prints its operator's page: the first on 127.0.0.1, the second on 127.0.0.2.
"$swh" studio -s day1 --port 0 > "$work/open.txt" &
pids+=($!)
"$swh" studio -s day1 --port 0 --bind 127.0.0.2 --token-file "$work/token" > "$work/tokened.txt" &
pids+=($!)
address_in() {
  for _ in $(seq 1 100); do
    grep -q "operator's page" "$1" 2>/dev/null && break
    sleep 0.1
  done
  sed -n "s/.*operator's page: \(http:[^?]*\).*/\1/p" "$1" | head -1
}
open_address=$(address_in "$work/open.txt")
tokened_address=$(address_in "$work/tokened.txt")
[ -n "$open_address" ] && [ -n "$tokened_address" ] || {
  echo "swh studio did not start:"; cat "$work"/open.txt "$work"/tokened.txt; exit 1; }
"$ingestd" --session day1 --settle 0.3 --rescan 1 > "$work/ingestd.txt" 2>&1 &
pids+=($!)

node "$root/web/test/studio_operator.test.mjs" "$open_address" "$work/store/catalog.sqlite" \
  "$work/sim/S01_L001_T01" "$work/drop/S01_L001_T01" "$tokened_address" "$(cat "$work/token")"
