#!/bin/bash
# A daemon's systemd unit (NAME@.service), as CMake wrote it for this build (its ExecStart the
# built daemon): `systemd-analyze verify` finds nothing wrong with it, and `systemd-analyze
# security` rates its exposure at most THRESHOLD (0–100; "1.8 OK" is 18).
#   unit_test.sh UNIT THRESHOLD
set -euo pipefail
unit=$1 threshold=$2
command -v systemd-analyze >/dev/null || { echo "systemd-analyze is absent: skipped"; exit 77; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
instance="$(basename "$unit" .service)day1.service"
cp "$unit" "$work/$instance"
cd "$work"
if ! out=$(systemd-analyze verify "$work/$instance" 2>&1) || [ -n "$out" ]; then
  echo "systemd-analyze verify:"; echo "$out"; exit 1
fi
report=$(systemd-analyze security --offline=true --no-pager "$instance" 2>&1 || true)
echo "$report" | tail -1
if ! systemd-analyze security --offline=true --no-pager --threshold="$threshold" \
    "$instance" >/dev/null 2>&1; then
  echo "exposure above $threshold:"; echo "$report" | grep '✗'; exit 1
fi
