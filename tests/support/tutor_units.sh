# Sourced by the shell tests: the tutor script performed once by the simulator, ingested,
# aligned, proposed, confirmed by the automatic demo analyst and built into a unit database.
#
#   tutor_units SWH ROOT WORK    leaves WORK/sim (the simulated takes), WORK/store and
#                                WORK/units.sqlite
tutor_units() {
  local swh=$1 root=$2 work=$3
  local grammar="$root/fixtures/grammars/tutor.grammar"
  export SWH_STORE="$work/store"
  "$swh" simulate --grammar "$grammar" --out "$work/sim" --renditions 1 >/dev/null
  "$swh" session create day1 --grammar "$grammar" --renditions 1 --mocap-origin 00:00:00:00 >/dev/null
  "$swh" ingest "$work"/sim/S01_* --session day1 >/dev/null
  "$swh" align --session day1 >/dev/null
  "$swh" propose --session day1 >/dev/null
  "$swh" review auto-confirm --session day1 --classes-from "$work/sim" >/dev/null
  "$swh" db build --out "$work/units.sqlite" >/dev/null
}
