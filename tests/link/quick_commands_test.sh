#!/usr/bin/env bash
# `swh` answers --version, timecode and probe of C3D, BVH and audio itself, and hands every other
# command to swh-commands: copied alone into an empty folder, it still answers the quick ones
# (the same output as swh-commands gives) and says what is missing for the rest.
#
#   tests/link/quick_commands_test.sh BUILD/apps/swh BUILD/apps/swh-commands SHARED_FIXTURES
set -euo pipefail
swh=$1
commands=$2
shared=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "quick_commands_test: $*" >&2; exit 1; }

cp "$swh" "$work/swh"
alone="$work/swh"
[ "$("$alone" --version)" = "$("$commands" --version)" ] || fail "--version differs"
for args in "01:00:00;00 --rate 29.97df --to frames" "107892 --rate 29.97df --json"; do
  # shellcheck disable=SC2086  # the arguments are words
  [ "$("$alone" timecode $args)" = "$("$commands" timecode $args)" ] || fail "timecode $args differs"
done
set +e
"$alone" timecode 25:00:00:00 --rate 25 >/dev/null 2>"$work/bad.txt"; bad=$?
"$commands" timecode 25:00:00:00 --rate 25 >/dev/null 2>"$work/bad2.txt"; bad2=$?
set -e
[ "$bad" -eq "$bad2" ] && [ "$bad" -ne 0 ] || fail "a bad timecode exits $bad alone, $bad2 in swh-commands"
cmp -s "$work/bad.txt" "$work/bad2.txt" || fail "a bad timecode's message differs"

if [ -d "$shared/c3d" ]; then
  for f in "$shared/c3d/Eb015pi.c3d" "$shared/bwf/sounddevices_A101_1.WAV"; do
    [ "$("$alone" probe "$f" --json)" = "$("$commands" probe "$f" --json)" ] || fail "probe $f differs"
  done
else
  echo "../shared/fixtures is absent: probe not compared"
fi

set +e
"$alone" grammar --help >/dev/null 2>"$work/missing.txt"; missing=$?
set -e
[ "$missing" -eq 70 ] && grep -q "swh-commands" "$work/missing.txt" ||
  fail "without swh-commands, 'swh grammar' exited $missing: $(cat "$work/missing.txt")"
"$swh" grammar --help | grep -q "grammar" || fail "swh beside swh-commands does not run grammar"
echo "swh answers --version, timecode and probe alone, and hands the rest to swh-commands"
