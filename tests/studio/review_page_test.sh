#!/bin/bash
# The analysts' review page end to end: a simulated take ingested, aligned and proposed, `swh
# studio` serving it, an analyst reviewing it with the keyboard in headless Chromium
# (web/test/studio.test.mjs), and the catalog holding exactly their decisions, in order.
#   tests/studio/review_page_test.sh BUILD_DIR
set -euo pipefail
build=$(readlink -f "$1")
root=$(readlink -f "$(dirname "$0")/../..")
swh="$build/apps/swh"
if [ ! -x /usr/bin/chromium ] || [ ! -d "$root/web/node_modules/playwright-core" ] ||
   [ ! -f /usr/share/assimp/models/BVH/01_01.bvh ]; then
  echo "chromium, web/node_modules or assimp-testmodels is absent: skipped"
  exit 77
fi
work=$(mktemp -d)
studio=""
cleanup() {
  [ -n "$studio" ] && kill "$studio" 2>/dev/null && wait "$studio" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
export SWH_STORE="$work/store"
grammar="$root/fixtures/grammars/tutor.grammar"
"$swh" simulate --grammar "$grammar" --out "$work/sim" --renditions 1 >/dev/null 2>&1
"$swh" session create day1 --grammar "$grammar" --mocap-origin 00:00:00:00 >/dev/null
"$swh" ingest "$work/sim/S01_L001_T01" --session day1 >/dev/null
"$swh" align --session day1 >/dev/null
"$swh" propose --session day1 >/dev/null
"$swh" studio -s day1 --port 0 > "$work/studio.txt" &
studio=$!
for _ in $(seq 1 100); do
  grep -q "take/L001_T01" "$work/studio.txt" 2>/dev/null && break
  sleep 0.1
done
address=$(grep -o 'http://[^ ]*/take/L001_T01' "$work/studio.txt" | head -1)
[ -n "$address" ] || { echo "swh studio did not start:"; cat "$work/studio.txt"; exit 1; }
node "$root/web/test/studio.test.mjs" "$address" ana "$work/store/catalog.sqlite"
