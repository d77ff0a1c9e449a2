#!/usr/bin/env bash
# Benchmarks of the DDS flight system (docs/dds.md#benchmarks). Prints numbers; asserts nothing.
#
#   tests/bench/dds_bench.sh [--bin DIR] latency | jitter [SECONDS] | speed | all
#
# latency  state-to-command latency through the executive in a lockstep 30x30 mission (the
#          simulator times clock tick -> command, p50/p99) next to `ddsperf` ping/pong round trip
#          on the same machine in the same run, and the executive's own IDWA cycle p50.
#          Target: latency p50 <= ddsperf p50 + IDWA cycle p50 + 200 us.
# jitter   the executive's real-time loop at 10 Hz for SECONDS (default 300) while the simulator
#          flies terrain-30-popups in real time: release jitter p50/p99/max, overruns.
#          Target: jitter p99 <= 1 ms with no overrun.
# speed    wall time of the lockstep 30x30 mission over DDS against `hexnav fly` of the same
#          scenario and seed. Target: within 10x.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bin=$here/build/release/bin
if [[ ${1:-} == --bin ]]; then bin=${2:?}; shift 2; fi
what=${1:-all}
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$here/deploy/cyclonedds-loopback.xml}
scenario=$here/sim/scenarios/terrain-30-popups.yaml
work=$(mktemp -d /tmp/hexnav-bench-XXXXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT

json() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2], {}, {'d': d}))" "$@"; }

ddsperf_rtt() {  # median and p99 (us) of ddsperf's per-second medians / p99s over 10 s
  ddsperf -i 90 -D 12 pong >"$work/pong.log" 2>&1 & local pong=$!
  pids+=("$pong")
  sleep 0.5
  ddsperf -i 90 -D 10 ping >"$work/ping.log" 2>&1 || true
  kill "$pong" 2>/dev/null || true
  python3 - "$work/ping.log" <<'PY'
import re, statistics, sys
med, p99 = [], []
for line in open(sys.argv[1]):
    m = re.search(r"50% ([0-9.]+)us .* 99% ([0-9.]+)us", line)
    if m:
        med.append(float(m.group(1))); p99.append(float(m.group(2)))
med, p99 = med[1:] or med, p99[1:] or p99   # the first second includes discovery
print(f"{statistics.median(med):.1f} {statistics.median(p99):.1f}")
PY
}

mission() {  # mission OUT [extra hexnav mission args]: a lockstep mission; prints its wall ms
  local out=$1; shift
  local t0 t1
  t0=$(date +%s%N)
  "$bin/hexnav" mission "$scenario" --seed 1 --out "$out" --domain 91 "$@" >"$out.log" 2>&1
  t1=$(date +%s%N)
  echo $(((t1 - t0) / 1000000))
}

latency() {
  echo "== state-to-command latency (lockstep mission, terrain-30-popups) vs ddsperf round trip"
  read -r rtt50 rtt99 < <(ddsperf_rtt)
  mission "$work/lat" >/dev/null
  local s=$work/lat/summary.json
  local l50 l99 c50
  l50=$(json "$s" "round(d['dds']['latency_us']['p50'], 1)")
  l99=$(json "$s" "round(d['dds']['latency_us']['p99'], 1)")
  c50=$(json "$s" "round(d['cycle_time_us']['p50'], 1)")
  echo "ddsperf round trip       p50 ${rtt50} us   p99 ${rtt99} us"
  echo "IDWA/executive cycle     p50 ${c50} us"
  echo "state -> command         p50 ${l50} us   p99 ${l99} us"
  python3 -c "import sys; a,b,c=map(float,sys.argv[1:]); t=b+c+200; print(f'target p50 <= {t:.1f} us: ' + ('met' if a <= t else 'NOT met'))" "$l50" "$rtt50" "$c50"
}

jitter() {
  local secs=${1:-300}
  echo "== real-time loop jitter at 10 Hz for ${secs} s (real-time flight of terrain-30-popups)"
  "$bin/hexnav-mission-planner" --domain 92 >"$work/jp.log" 2>&1 & pids+=($!)
  "$bin/hexnav-executive" --domain 92 --realtime --rt-priority 50 --exit-after "$secs" --stats-json "$work/jitter.json" \
    >"$work/je.log" 2>&1 & local ex=$!
  pids+=("$ex")
  "$bin/hexnav-sim" "$scenario" --domain 92 --realtime --max-time "$secs" --out "$work/jit" >"$work/js.log" 2>&1 || true
  wait "$ex" || true
  grep -iE "sched|mlock|memory" "$work/je.log" | head -3 || true
  json "$work/jitter.json" "'cycles %d, overruns %d, jitter p50 %.1f us, p99 %.1f us, max %.1f us; work p50 %.1f us, p99 %.1f us, max %.1f us' % (d['cycles'], d['overruns'], d['jitter_us']['p50'], d['jitter_us']['p99'], d['jitter_us']['max'], d['work_us']['p50'], d['work_us']['p99'], d['work_us']['max'])"
  json "$work/jitter.json" "'target jitter p99 <= 1000 us with no overrun: ' + ('met' if d['jitter_us']['p99'] <= 1000 and d['overruns'] == 0 else 'NOT met')"
}

speed() {
  echo "== lockstep mission over DDS vs hexnav fly (terrain-30-popups, seed 1)"
  local t0 t1 fly_ms mission_ms
  t0=$(date +%s%N)
  "$bin/hexnav" fly "$scenario" --seed 1 --out "$work/fly" >/dev/null 2>&1 || true
  t1=$(date +%s%N)
  fly_ms=$(((t1 - t0) / 1000000))
  mission_ms=$(mission "$work/speed")
  local sim_s
  sim_s=$(json "$work/speed/summary.json" "d['total_time_s']")
  echo "hexnav fly               ${fly_ms} ms wall for ${sim_s} s simulated"
  echo "hexnav mission (DDS)     ${mission_ms} ms wall (3 processes, incl. start-up and planning)"
  python3 -c "import sys; f,m=map(float,sys.argv[1:]); r=m/f; print(f'ratio {r:.1f}x: target <= 10x ' + ('met' if r <= 10 else 'NOT met'))" "$fly_ms" "$mission_ms"
  cmp -s "$work/fly/trajectory.csv" "$work/speed/trajectory.csv" && echo "trajectories identical" || echo "trajectories DIFFER"
}

case $what in
  latency) latency ;;
  jitter) jitter "${2:-300}" ;;
  speed) speed ;;
  all) latency; echo; speed; echo; jitter "${2:-300}" ;;
  *) echo "usage: dds_bench.sh [--bin DIR] latency | jitter [SECONDS] | speed | all" >&2; exit 2 ;;
esac
