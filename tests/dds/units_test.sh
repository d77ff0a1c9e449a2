#!/usr/bin/env bash
# The service units' command lines are real: each ExecStart of deploy/systemd/, with the
# environment of deploy/systemd/hexnav.env and the binaries of this build, starts and parses.
# Planner, executive and bridge run for 3 s (--exit-after) and must exit 0; the simulator, with no
# planner to answer it, must fail for that reason (exit 1), not for its command line (exit 2).
# First, without credentials and without HEXNAV_PLAIN=1, the planner and the executive must
# refuse to start (exit 2: fail closed).
#
#   tests/dds/units_test.sh BIN_DIR SOURCE_DIR DOMAIN
set -euo pipefail
bin=${1:?}; src=${2:?}; domain=${3:?}
work=$(mktemp -d /tmp/hexnav-units-XXXXXX)
trap 'rm -rf "$work"' EXIT
export CYCLONEDDS_URI="file://$src/deploy/cyclonedds-loopback.xml"
mkdir -p "$work/scenarios"
cp "$src/sim/scenarios/u-trap-20.yaml" "$work/scenarios/u-trap-20.yaml"

exec_start() {  # exec_start UNIT [INSTANCE]: its ExecStart, variables and paths for this build
  local line
  line=$(grep '^ExecStart=' "$src/deploy/systemd/$1" | head -n1)
  line=${line#ExecStart=}
  line=${line//'${HEXNAV_DOMAIN}'/$domain}
  line=${line//'${HEXNAV_VEHICLE_ID}'/1}
  line=${line//\/usr\/local\/bin\//$bin/}
  line=${line//\/etc\/hexnav\/scenarios\//$work/scenarios/}
  line=${line//\/var\/lib\/hexnav\//$work/out/}
  line=${line//%i/${2:-}}
  echo "$line"
}

grep -q '^HEXNAV_DOMAIN=' "$src/deploy/systemd/hexnav.env"
grep -q '^HEXNAV_VEHICLE_ID=' "$src/deploy/systemd/hexnav.env"
grep -q '^CYCLONEDDS_URI=' "$src/deploy/systemd/hexnav.env"

# Fail closed (docs/security.md#fail-closed): a unit installed without credentials and without
# HEXNAV_PLAIN=1 refuses to start, exit 2 (RestartPreventExitStatus=2: not restarted), saying so;
# one whose drop-in names a missing directory names it.
for unit in hexnav-mission-planner.service hexnav-executive.service hexnav-bridge.service; do  # the restarting ones (the simulator's unit does not restart)
  grep -q '^RestartPreventExitStatus=2' "$src/deploy/systemd/$unit" || { echo "units_test: FAILED: $unit restarts a refusal"; exit 1; }
done
for unit in hexnav-mission-planner.service hexnav-executive.service; do
  cmd=$(exec_start "$unit")
  set +e
  env -u HEXNAV_PLAIN -u HEXNAV_SECURITY_DIR $cmd --exit-after 3 >"$work/$unit.closed.log" 2>&1
  status=$?
  HEXNAV_SECURITY_DIR=$work/no-such-credentials $cmd --exit-after 3 >"$work/$unit.missing.log" 2>&1
  status_missing=$?
  set -e
  if ((status != 2)) || ! grep -q "no credentials and plain not asked for" "$work/$unit.closed.log"; then
    cat "$work/$unit.closed.log"; echo "units_test: FAILED: $unit without credentials exited $status, not 2 with the reason"; exit 1
  fi
  if ((status_missing != 2)) || ! grep -q "$work/no-such-credentials: missing" "$work/$unit.missing.log"; then
    cat "$work/$unit.missing.log"; echo "units_test: FAILED: $unit with a missing HEXNAV_SECURITY_DIR exited $status_missing"; exit 1
  fi
done
export HEXNAV_PLAIN=1  # what install-services.sh --plain's drop-in sets: plain, asked for

for unit in hexnav-mission-planner.service hexnav-executive.service hexnav-bridge.service; do
  cmd=$(exec_start "$unit")
  cmd=${cmd//--port 8765/--port 0}  # the bridge: any free port, so no other listener can collide
  echo "units_test: $unit: $cmd --exit-after 3"
  # The executive's unit asks for SCHED_FIFO; whether it gets it depends on the machine, and it
  # runs either way (saying so).
  if ! $cmd --exit-after 3 >"$work/$unit.log" 2>&1; then
    cat "$work/$unit.log"; echo "units_test: FAILED: $unit's command line did not run cleanly"; exit 1
  fi
done

cmd=$(exec_start hexnav-sim@.service u-trap-20)
echo "units_test: hexnav-sim@u-trap-20: $cmd --start-timeout 2"
set +e
$cmd --start-timeout 2 >"$work/sim.log" 2>&1
status=$?
set -e
cat "$work/sim.log"
if ((status != 1)); then echo "units_test: FAILED: hexnav-sim exited $status (want 1: no planner answered)"; exit 1; fi
echo "units_test: OK"
