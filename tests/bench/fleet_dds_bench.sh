#!/usr/bin/env bash
# Fleet lockstep wall time over DDS against hexnav fly (docs/hil-sim.md#benchmarks-fleets).
# Prints numbers; asserts nothing.
#
#   tests/bench/fleet_dds_bench.sh [--bin DIR] [--before DIR] [--runs N] [--config builtin|plain] [SCENARIO ...]
#
# --before DIR: another build's bin/ (e.g. main's), whose `hexnav mission` runs in every round too,
# right after this build's, so that before and after share the run's load.
# --config: deploy/cyclonedds-loopback.xml (builtin, the default) or tests/dds/cyclonedds-plain.xml
# (plain: a user's loopback config with Cyclone's own timing).
#
# For each fleet scenario (default: fleet-corridor-2, fleet-cross-4, fleet-terrain-30-8), N runs
# (default 3) alternating `hexnav fly` and `hexnav mission` (lockstep: one planner, one executive
# per vehicle, one simulator; start-up and planning included), seed 1: the wall times, their
# medians and ratio, the simulator's tick latency (all commands of a tick in), and whether every
# vehicle's trajectory.csv is hexnav fly's.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bin=$here/build/release/bin
runs=3
before=
while [[ $# -gt 0 ]]; do
  case $1 in
    --bin) bin=${2:?}; shift 2 ;;
    --before) before=${2:?}; shift 2 ;;
    --runs) runs=${2:?}; shift 2 ;;
    --config)
      case ${2:?} in
        builtin) export CYCLONEDDS_URI=file://$here/deploy/cyclonedds-loopback.xml ;;
        plain) export CYCLONEDDS_URI=file://$here/tests/dds/cyclonedds-plain.xml ;;
        *) echo "fleet_dds_bench.sh: --config builtin|plain" >&2; exit 2 ;;
      esac
      shift 2 ;;
    *) break ;;
  esac
done
scenarios=("$@")
[[ ${#scenarios[@]} -gt 0 ]] || scenarios=(fleet-corridor-2 fleet-cross-4 fleet-terrain-30-8)
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$here/deploy/cyclonedds-loopback.xml}
# Plain runs are asked for explicitly (hexnav mission and the services refuse to run plain
# otherwise: docs/security.md#fail-closed); --secure / --security still run secured.
export HEXNAV_PLAIN=1
echo "(Cyclone config: $CYCLONEDDS_URI)"
work=$(mktemp -d /tmp/hexnav-fleet-bench-XXXXXX)
trap 'rm -rf "$work"' EXIT

json() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2], {}, {'d': d}))" "$@"; }
# ms_of LOG CMD...: the wall ms of CMD, its output in LOG; a failed run's last lines go to stderr.
ms_of() {
  local log=$1 t0 t1 rc=0
  shift
  t0=$(date +%s%N)
  "$@" >"$log" 2>&1 || rc=$?
  t1=$(date +%s%N)
  if [[ $rc -ne 0 ]]; then
    echo "  ($(basename "$1") $2 exited $rc:" >&2
    tail -n 5 "$log" | sed 's/^/    /' >&2
    echo "  )" >&2
  fi
  echo $(((t1 - t0) / 1000000))
}

for name in "${scenarios[@]}"; do
  scen=$here/sim/scenarios/$name.yaml
  [[ -f $scen ]] || scen=$name
  echo "== $name: lockstep fleet over DDS vs hexnav fly, $runs runs, seed 1"
  : >"$work/rows"
  for ((r = 1; r <= runs; r++)); do
    fly_ms=$(ms_of "$work/fly-$r.log" "$bin/hexnav" fly "$scen" --seed 1 --out "$work/fly-$r")
    mission_ms=$(ms_of "$work/mission-$r.log" "$bin/hexnav" mission "$scen" --seed 1 --out "$work/mission-$r" --domain $((100 + r)))
    same=identical
    for d in "$work/fly-$r"/vehicle-*; do
      cmp -s "$d/trajectory.csv" "$work/mission-$r/$(basename "$d")/trajectory.csv" || same=DIFFER
    done
    lat=$(json "$work/mission-$r/summary.json" "'%.1f %.1f %d %d' % (d['dds']['latency_us']['p50'], d['dds']['latency_us']['p99'], d['dds']['ticks'], len(d['vehicles']))" 2>/dev/null || echo "nan nan 0 0")
    before_ms=0
    if [[ -n $before ]]; then
      before_ms=$(ms_of "$work/before-$r.log" "$before/hexnav" mission "$scen" --seed 1 --out "$work/before-$r" --domain $((110 + r)))
    fi
    echo "$fly_ms $mission_ms $same $lat $before_ms" >>"$work/rows"
    echo "  run $r: hexnav fly $fly_ms ms, hexnav mission $mission_ms ms${before:+ (before: $before_ms ms)}, trajectories $same, tick latency p50/p99 $(echo "$lat" | awk '{print $1 " / " $2}') us over $(echo "$lat" | awk '{print $3}') ticks"
  done
  python3 - "$work/rows" <<'PY'
import statistics, sys
rows = [l.split() for l in open(sys.argv[1])]
fly = [float(r[0]) for r in rows]
mis = [float(r[1]) for r in rows]
same = sum(r[2] == "identical" for r in rows)
v = rows[0][6]
print(f"  {v} vehicles: hexnav fly median {statistics.median(fly):.0f} ms ({min(fly):.0f}-{max(fly):.0f}), "
      f"hexnav mission median {statistics.median(mis):.0f} ms ({min(mis):.0f}-{max(mis):.0f}), "
      f"ratio of medians {statistics.median(mis) / statistics.median(fly):.2f}x; trajectories identical in {same} of {len(rows)}")
bef = [float(r[7]) for r in rows if len(r) > 7 and float(r[7]) > 0]
if bef:
    print(f"  before: hexnav mission median {statistics.median(bef):.0f} ms ({min(bef):.0f}-{max(bef):.0f}), "
          f"ratio of medians {statistics.median(bef) / statistics.median(fly):.2f}x")
PY
done
echo "(load average: $(cut -d' ' -f1-3 /proc/loadavg))"
