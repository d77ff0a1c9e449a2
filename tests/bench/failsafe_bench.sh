#!/usr/bin/env bash
# Benchmark of the command-loss fail-safe (docs/hil-sim.md#command-loss-fail-safe). Prints
# numbers; asserts nothing.
#
#   tests/bench/failsafe_bench.sh [--bin DIR] [SPEED] [KILLS] [OUTAGE_S]
#
# Flies a small zig-zag map in real time at SPEED (default 1) and SIGKILLs hexnav-executive
# KILLS times (default 3), each time restarting it OUTAGE_S simulated seconds later (default 8:
# long enough for the vehicle to brake from v_max to its hold). Prints, per event, the wall time
# from the last command to the vehicle's fail-safe braking (engage_ms: the deadline plus at most
# a period), the simulated time from there to the hold speed (brake_s), and the flight's outcome.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bin=$here/build/release/bin
if [[ ${1:-} == --bin ]]; then bin=${2:?}; shift 2; fi
speed=${1:-1}
kills=${2:-3}
outage=${3:-8}
domain=${HEXNAV_BENCH_DOMAIN:-97}
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$here/deploy/cyclonedds-loopback.xml}
# Plain runs are asked for explicitly (hexnav mission and the services refuse to run plain
# otherwise: docs/security.md#fail-closed); --secure / --security still run secured.
export HEXNAV_PLAIN=1
work=$(mktemp -d /tmp/hexnav-bench-XXXXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  [[ -n ${HEXNAV_BENCH_KEEP:-} ]] && echo "kept $work" || rm -rf "$work"
}
trap cleanup EXIT

cat >"$work/zigzag.yaml" <<'EOF'
name: failsafe-10
grid:
  layout: hex
  rows: 10
  cols: 10
  spacing_m: 600
  map: |
    .........G
    ..........
    ..........
    ######....
    ..........
    ..........
    ....######
    ..........
    ..........
    S.........
start: [0, 0]
goal: [9, 9]
EOF

exec_args=(--domain "$domain" --rt-priority 0 --no-mlock --speed "$speed")
"$bin/hexnav-mission-planner" --domain "$domain" >"$work/planner.log" 2>&1 & pids+=($!)
"$bin/hexnav-executive" "${exec_args[@]}" >"$work/exec0.log" 2>&1 & exec_pid=$!
# The executive may be away longer than the default 5 s of wall time without a command.
"$bin/hexnav-sim" "$work/zigzag.yaml" --domain "$domain" --realtime --speed "$speed" --step-timeout 600 \
  --out "$work/out" >"$work/sim.log" 2>&1 & sim_pid=$!
pids+=("$sim_pid")
wall() { python3 -c "print($1 / $speed)"; }
sleep "$(wall 20)"
for ((i = 1; i <= kills; i++)); do
  kill -KILL "$exec_pid"; wait "$exec_pid" 2>/dev/null || true
  sleep "$(wall "$outage")"
  "$bin/hexnav-executive" "${exec_args[@]}" >"$work/exec$i.log" 2>&1 & exec_pid=$!
  sleep "$(wall 25)"
done
pids+=("$exec_pid")
wait "$sim_pid" || true
python3 - "$work/out/summary.json" "$speed" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
f = d["dds"]["failsafe"]
print(f"speed {sys.argv[2]}x: reached {d['reached']}, violations {d['violations']}, {d['total_time_s']:.1f} s simulated")
print(f"fail-safe events {f['events']}, {f['ticks']} periods flown by the autopilot's hold")
print("engage_ms (last command -> braking, wall):", ", ".join(f"{x:.1f}" for x in f["engage_ms"]))
print("brake_s (braking -> hold speed, simulated):", ", ".join(f"{x:.1f}" for x in f["brake_s"]))
PY
