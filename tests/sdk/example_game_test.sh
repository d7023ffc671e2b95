#!/usr/bin/env bash
# The game's SDK as a game meets it: swh installed into a fresh prefix (`cmake --install
# --component sdk`), examples/game configured against it with find_package(swh), built and run
# on a unit database of the tutor script; its reply must be byte for byte what `swh synth`
# writes for the same context, selection and seed. Also: the library's soname, what it exports
# and loads, a build through pkg-config alone, and the errors a game sees.
#
#   tests/sdk/example_game_test.sh BUILD_DIR [COMPILER_FLAGS]
#
# COMPILER_FLAGS: what the game is compiled and linked with besides, e.g. the sanitizers of a
# sanitized build, whose library needs its runtime loaded first.
set -euo pipefail
build=$(cd "$1" && pwd)
flags=${2:-}
root=$(cd "$(dirname "$0")/../.." && pwd)
swh="$build/apps/swh"
if [ ! -f /usr/share/assimp/models/BVH/01_01.bvh ]; then
  echo "assimp-testmodels is absent (the simulator's skeleton): skipped"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "example_game_test: $*" >&2; exit 1; }

prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" --component sdk >/dev/null
for f in include/swh/character.hpp include/swh/error.hpp include/swh/version.hpp \
         include/swh/enum_names.hpp include/swh/gesture_class.hpp \
         lib/cmake/swh/swhConfig.cmake lib/cmake/swh/swhConfigVersion.cmake lib/pkgconfig/swh.pc; do
  [ -f "$prefix/$f" ] || fail "the SDK installs no $f"
done
library=$(readlink -f "$prefix"/lib/libswh_synth.so)
readelf -d "$library" | grep -q 'SONAME.*\[libswh_synth\.so\.0\]' || fail "libswh_synth.so has no soname libswh_synth.so.0"
# Only the public API is exported: nothing of unit selection, realization or SQLite.
internals=$(nm -D --defined-only "$library" | c++filt | grep -E 'swh::(synth|unitdb|sqlite|author|formats|motion)::' || true)
[ -z "$internals" ] || fail "libswh_synth.so exports internals: $(head -3 <<<"$internals")"
"$root/tests/link/loads_none_of.sh" "$library" opencv aravis v4l pocketsphinx avformat avcodec espeak ltc xml2

game="$work/game"
cmake -S "$root/examples/game" -B "$game" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" >/dev/null
cmake --build "$game" >/dev/null

# shellcheck source=../support/tutor_units.sh
. "$root/tests/support/tutor_units.sh"
tutor_units "$swh" "$root" "$work"

context=$(head -1 "$root/fixtures/grammars/tutor-contexts.jsonl")
mkdir -p "$work/reply"
"$game/tutor_game" "$work/units.sqlite" "$context" "$work/reply/utterance" >"$work/game.txt"
cat "$work/game.txt"
grep -q "^swh 0\.1\.0 (headers 0\.1\.0), tutor.grammar" "$work/game.txt" || fail "the game did not name swh's version and the grammar"
"$swh" synth --db "$work/units.sqlite" -c "$context" --strategy sample --seed 7 --out "$work/swh" >/dev/null
for ext in wav bvh json; do
  cmp -s "$work/reply/utterance.$ext" "$work/swh/utterance.$ext" ||
    fail "the game's utterance.$ext differs from what swh synth writes"
done
phrases=$(grep -c '^  ' "$work/game.txt")
[ "$phrases" -ge 2 ] || fail "the reply has $phrases phrase(s)"
[ "$(grep -c '"edge":' "$work/reply/utterance.json")" -eq "$phrases" ] || fail "the timeline's phrases differ from the printed ones"

# A game built with pkg-config alone links the same library.
# shellcheck disable=SC2086  # the flags are words
PKG_CONFIG_PATH="$prefix/lib/pkgconfig" c++ -std=c++17 $flags "$root/examples/game/main.cpp" -o "$work/pc_game" \
  $(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags --libs swh)
LD_LIBRARY_PATH="$prefix/lib" "$work/pc_game" "$work/units.sqlite" "$context" "$work/pc" >/dev/null
cmp -s "$work/pc.json" "$work/swh/utterance.json" || fail "the pkg-config build's reply differs"

# What a game sees when it is refused: exit 1 and swh's message.
set +e
"$game/tutor_game" "$work/units.sqlite" '{"type": ' "$work/bad" 2>"$work/err1.txt"; bad_json=$?
"$game/tutor_game" "$work/nothing.sqlite" "$context" "$work/bad" 2>"$work/err2.txt"; no_file=$?
set -e
[ "$bad_json" -eq 1 ] && grep -q 'tutor_game: ' "$work/err1.txt" || fail "a malformed context was not refused: $(cat "$work/err1.txt")"
[ "$no_file" -eq 1 ] && grep -q 'nothing.sqlite' "$work/err2.txt" || fail "a missing database was not refused by name: $(cat "$work/err2.txt")"
echo "example game: installed SDK, find_package and pkg-config builds, $phrases phrases, identical to swh synth"
