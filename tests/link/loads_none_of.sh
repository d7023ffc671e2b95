#!/usr/bin/env bash
# Whether a program of the build loads none of the given libraries, by the loader's own closure
# (ldd): what reads a C3D must not bring OpenCV, libav or SQLite along, nor the game's synthesis
# any capture library.
#
#   tests/link/loads_none_of.sh build/tests/fuzz/c3d_fuzz opencv avformat sqlite3
set -euo pipefail
program=$1
shift
[ -f "$program" ] || { echo "loads_none_of: $program is not a built program or library" >&2; exit 2; }
closure=$(ldd "$program")
loaded=$(grep -c '=>' <<<"$closure" || true)
[ "$loaded" -gt 0 ] || { echo "loads_none_of: ldd lists no shared objects for $program" >&2; exit 2; }
status=0
for library in "$@"; do
  if found=$(grep -E "lib${library}[-.0-9]*\.so" <<<"$closure"); then
    echo "$(basename "$program") loads lib$library: $found" >&2
    status=1
  fi
done
[ "$status" -eq 0 ] && echo "$(basename "$program"): $loaded shared objects, none of: $*"
exit "$status"
