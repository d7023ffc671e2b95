#!/usr/bin/env bash
# The viewer end to end: utterances synthesized by swh from a simulated session (the tutor
# script performed once, reviewed by the automatic analyst), their page made, opened in headless
# Chromium from file:// and from `swh serve`, played; the pixels must show the skeleton moving and
# the cursor advancing (web/test/viewer.test.mjs). Saves the screenshot the README shows as
# BUILD/web/viewer.png.
#
#   tests/web/viewer_test.sh BUILD_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
root=$(cd "$(dirname "$0")/../.." && pwd)
swh="$build/apps/swh"
if [ ! -f /usr/share/assimp/models/BVH/01_01.bvh ]; then
  echo "assimp-testmodels is absent (the simulator's skeleton): skipped"
  exit 77
fi
for tool in /usr/bin/chromium /usr/bin/curl "$root/web/node_modules/playwright-core"; do
  [ -e "$tool" ] || { echo "$tool is missing: run scripts/bootstrap" >&2; exit 1; }
done
work=$(mktemp -d)
serving=
cleanup() {
  [ -n "$serving" ] && kill "$serving" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
# shellcheck source=../support/tutor_units.sh
. "$root/tests/support/tutor_units.sh"
tutor_units "$swh" "$root" "$work"
n=0
while read -r context; do
  n=$((n + 1))
  "$swh" synth --db "$work/units.sqlite" -c "$context" --strategy dp --out "$work/out/u$n" >/dev/null
  "$swh" preview "$work/out/u$n" --width 640 --height 360 >/dev/null
done < <(head -2 "$root/fixtures/grammars/tutor-contexts.jsonl")
node "$root/web/make-index.mjs" "$work/out" --viewer "$build/web/viewer.js"
mkdir -p "$build/web"
echo "== from file://"
node "$root/web/test/viewer.test.mjs" "$work/out" --utterances 2 --screenshot "$build/web/viewer.png"
echo "== from swh serve"
"$swh" serve "$work/out" --port 0 > "$work/serve.txt" &
serving=$!
for _ in $(seq 1 50); do
  grep -q "^serving" "$work/serve.txt" 2>/dev/null && break
  sleep 0.1
done
url=$(sed -n 's/^serving .* at \(http:[^ ]*\) .*/\1/p' "$work/serve.txt")
[ -n "$url" ] || { echo "swh serve printed no address: $(cat "$work/serve.txt")" >&2; exit 1; }
node "$root/web/test/viewer.test.mjs" "$work/out" --utterances 2 --url "$url"
# Only the folder is served: a path that climbs out of it is refused, and so is a missing file.
touch "$work/secret.txt"
for escape in "../secret.txt" "%2e%2e/secret.txt" "u1/../../secret.txt"; do
  code=$(curl -s -o /dev/null -w '%{http_code}' --path-as-is "${url}${escape}")
  [ "$code" = 400 ] || [ "$code" = 404 ] || { echo "swh serve answered $code for $escape" >&2; exit 1; }
done
[ "$(curl -s -o /dev/null -w '%{http_code}' "${url}nothing.html")" = 404 ]
[ "$(curl -s -o /dev/null -w '%{http_code}' "${url}u1/utterance.mp4")" = 200 ]
echo "swh serve keeps to its folder"
kill -TERM "$serving"
wait "$serving"
serving=
echo "swh serve stopped cleanly on SIGTERM"
