#!/bin/bash
# A systemd service of swh (a daemon's NAME@.service, or the nightly job's), as CMake wrote it
# for this build (its ExecStart the built program): `systemd-analyze verify` finds nothing wrong
# with it or with the units beside it (a timer that starts it), and `systemd-analyze security`
# rates its exposure at most THRESHOLD (0–100; "1.8 OK" is 18).
#   unit_test.sh UNIT THRESHOLD [OTHER_UNIT...]
set -euo pipefail
unit=$1 threshold=$2
shift 2
command -v systemd-analyze >/dev/null || { echo "systemd-analyze is absent: skipped"; exit 77; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
name=$(basename "$unit")
instance=${name/@.service/@day1.service}
cp "$unit" "$work/$instance"
verified=("$work/$instance")
for other in "$@"; do
  cp "$other" "$work/"
  verified+=("$work/$(basename "$other")")
done
cd "$work"
if ! out=$(systemd-analyze verify "${verified[@]}" 2>&1) || [ -n "$out" ]; then
  echo "systemd-analyze verify:"; echo "$out"; exit 1
fi
report=$(systemd-analyze security --offline=true --no-pager "$instance" 2>&1 || true)
echo "$report" | tail -1
if ! systemd-analyze security --offline=true --no-pager --threshold="$threshold" \
    "$instance" >/dev/null 2>&1; then
  echo "exposure above $threshold:"; echo "$report" | grep '✗'; exit 1
fi
