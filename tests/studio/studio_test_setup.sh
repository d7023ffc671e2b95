# Sourced by the studio's browser tests: the tools they need (else the test is skipped, 77), a
# work folder removed on exit with every program the test started (added to `pids`, or its pid
# written to WORK/NAME.pid by a subshell that started it), the tutor
# script simulated once into WORK/sim, and SWH_STORE in WORK/store.
#
#   source "$(dirname "$0")/studio_test_setup.sh" BUILD_DIR   # sets build root swh grammar work
build=$(readlink -f "$1")
root=$(readlink -f "$(dirname "${BASH_SOURCE[0]}")/../..")
swh="$build/apps/swh"
if [ ! -x /usr/bin/chromium ] || [ ! -d "$root/web/node_modules/playwright-core" ] ||
   [ ! -f /usr/share/assimp/models/BVH/01_01.bvh ]; then
  echo "chromium, web/node_modules or assimp-testmodels is absent: skipped"
  exit 77
fi
work=$(mktemp -d)
pids=()
cleanup() {
  local status=$? file
  for file in "$work"/*.pid; do [ -f "$file" ] && pids+=("$(cat "$file")"); done
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  # A program started by a subshell is not this shell's child: wait returns at once for it.
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  rm -rf "$work"
  exit "$status"
}
trap cleanup EXIT
export SWH_STORE="$work/store"
grammar="$root/fixtures/grammars/tutor.grammar"
"$swh" simulate --grammar "$grammar" --out "$work/sim" --renditions 1 >/dev/null 2>&1
