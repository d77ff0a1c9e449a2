#!/usr/bin/env bash
# Benchmarks of the DDS flight system (docs/dds.md#benchmarks). Prints numbers; asserts nothing.
#
#   tests/bench/dds_bench.sh [--bin DIR] [--config builtin|plain] latency | jitter [SECONDS] | speed | loss [RUNS] | targets [RUNS] | all
#
# --config  the Cyclone config every process uses: builtin (deploy/cyclonedds-loopback.xml, the
#           built-in config's timing; the default) or plain (tests/dds/cyclonedds-plain.xml: a
#           user's loopback config with Cyclone's own timing, as deploy/cyclonedds-multihost.xml).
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
# loss     packet loss (`hexnav mission --loss`, Cyclone's XmitLossiness added to the config in
#          use): RUNS (default 3) lockstep 30x30 missions at 0, 10 and 20 % loss, alternating,
#          wall time (median) and state-to-command latency, each trajectory compared with
#          `hexnav fly`'s; then real-time flights of terrain-20-popups at 10x under 0, 10 and 20 %
#          loss: outcome, violations, the simulator's loop jitter, fail-safe events.
#          Target: lockstep at 10 % loss within 5x of lossless (on either config). Not part of `all`.
# targets  lockstep on both configs in one run (issue "Lockstep at full speed on any DDS
#          configuration"): RUNS (default 3) rounds, each alternating `hexnav fly`, then
#          `hexnav mission` on the built-in and the plain config, lossless and at 10 % loss, for
#          terrain-30-popups, and fleet-cross-4 lossless on both; medians, ratios to the same
#          run's `hexnav fly`, and trajectories against hexnav fly's. Targets: plain single
#          vehicle and fleet-cross-4 within 3x of hexnav fly; 10 % loss within 5x of lossless on
#          both configs. Ignores --config. Not part of `all`.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bin=$here/build/release/bin
builtin_uri=file://$here/deploy/cyclonedds-loopback.xml
plain_uri=file://$here/tests/dds/cyclonedds-plain.xml
while [[ ${1:-} == --* ]]; do
  case $1 in
    --bin) bin=${2:?}; shift 2 ;;
    --config)
      case ${2:?} in
        builtin) export CYCLONEDDS_URI=$builtin_uri ;;
        plain) export CYCLONEDDS_URI=$plain_uri ;;
        *) echo "dds_bench.sh: --config builtin|plain" >&2; exit 2 ;;
      esac
      shift 2 ;;
    *) echo "dds_bench.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
what=${1:-all}
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-$builtin_uri}
echo "(Cyclone config: $CYCLONEDDS_URI)"
# Plain runs (no DDS Security) are asked for explicitly (hexnav mission and the services refuse to
# run plain otherwise: docs/security.md#fail-closed); --secure / --security still run secured.
export HEXNAV_PLAIN=1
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

loss() {
  local runs=${1:-3} r l ms
  echo "== lockstep terrain-30-popups under packet loss, $runs runs each, alternating (wall ms incl. start-up and planning)"
  "$bin/hexnav" fly "$scenario" --seed 1 --out "$work/lfly" >/dev/null 2>&1 || true
  for ((r = 1; r <= runs; r++)); do
    for l in 0 100 200; do
      ms=$(mission "$work/loss-$l-$r" --loss "$l") || ms=failed
      local same=differs
      cmp -s "$work/lfly/trajectory.csv" "$work/loss-$l-$r/trajectory.csv" && same=identical
      echo "$l $ms $same $(json "$work/loss-$l-$r/summary.json" "'%.1f %.1f %.1f %d %d %d' % (d['dds']['latency_us']['p50'], d['dds']['latency_us']['p99'], d['dds']['latency_us']['max'], d['dds']['step_timeouts'], d['dds']['rexmit_bytes']['vehicle_state'], d['dds']['rexmit_bytes']['sim_clock'])") $(json "$work/loss-$l-$r/summary.json" "d['dds'].get('resends', 0)")" \
        | tee -a "$work/loss.txt" | awk '{printf "  loss %4.1f %%  %6s ms  %s  state->command p50 %s us p99 %s us max %s us  step timeouts %s  rexmit state %s B clock %s B  ticks sent again %s\n", $1/10, $2, $3, $4, $5, $6, $7, $8, $9, $10}'
    done
  done
  python3 - "$work/loss.txt" <<'PY'
import statistics, sys
rows = [l.split() for l in open(sys.argv[1])]
med = {}
for loss in ("0", "100", "200"):
    ms = [float(r[1]) for r in rows if r[0] == loss and r[1] != "failed"]
    p50 = [float(r[3]) for r in rows if r[0] == loss]
    p99 = [float(r[4]) for r in rows if r[0] == loss]
    ident = sum(r[2] == "identical" for r in rows if r[0] == loss)
    med[loss] = statistics.median(ms) if ms else float("nan")
    print(f"loss {int(loss) / 10:4.1f} %: wall median {med[loss]:.0f} ms ({min(ms):.0f}-{max(ms):.0f}), "
          f"state->command p50 median {statistics.median(p50):.1f} us, p99 median {statistics.median(p99):.1f} us, "
          f"{ident}/{len(p50)} trajectories identical to hexnav fly")
for loss in ("100", "200"):
    r = med[loss] / med["0"]
    note = (": target <= 5x " + ("met" if r <= 5 else "NOT met")) if loss == "100" else ""
    print(f"loss {int(loss) / 10:4.1f} % / lossless: {r:.2f}x{note}")
PY
  echo "== real time under packet loss (terrain-20-popups, 10x)"
  local rt=$here/sim/scenarios/terrain-20-popups.yaml
  for l in 0 100 200; do
    "$bin/hexnav" mission "$rt" --seed 1 --realtime --speed 10 --loss "$l" --out "$work/rt-$l" --domain 91 >"$work/rt-$l.log" 2>&1 || true
    json "$work/rt-$l/summary.json" "'  loss %4.1f %%: reached %s, violations %d, min clearance %.1f m, %.1f s simulated; sim loop jitter p50 %.1f us p99 %.1f us max %.1f us, overruns %d; fail-safe events %d (%d periods); rexmit state %d B clock %d B' % ($l / 10, d['reached'], d['violations'], d['min_clearance_m'], d['total_time_s'], d['dds']['loop']['jitter_us']['p50'], d['dds']['loop']['jitter_us']['p99'], d['dds']['loop']['jitter_us']['max'], d['dds']['loop']['overruns'], d['dds']['failsafe']['events'], d['dds']['failsafe']['ticks'], d['dds']['rexmit_bytes']['vehicle_state'], d['dds']['rexmit_bytes']['sim_clock'])"
  done
}

targets() {
  local runs=${1:-3} r cfg l ms
  local fleet=$here/sim/scenarios/fleet-cross-4.yaml
  echo "== lockstep on the built-in and the plain config, $runs rounds (wall ms incl. start-up and planning; ratios to hexnav fly of the same round)"
  : >"$work/targets.txt"
  for ((r = 1; r <= runs; r++)); do
    local t0 t1 fly_ms ffly_ms
    t0=$(date +%s%N); "$bin/hexnav" fly "$scenario" --seed 1 --out "$work/tfly-$r" >/dev/null 2>&1 || true; t1=$(date +%s%N)
    fly_ms=$(((t1 - t0) / 1000000))
    t0=$(date +%s%N); "$bin/hexnav" fly "$fleet" --seed 1 --out "$work/tffly-$r" >/dev/null 2>&1 || true; t1=$(date +%s%N)
    ffly_ms=$(((t1 - t0) / 1000000))
    echo "fly single $fly_ms identical 0" >>"$work/targets.txt"
    echo "fly fleet $ffly_ms identical 0" >>"$work/targets.txt"
    for cfg in builtin plain; do
      local uri=$builtin_uri; [[ $cfg == plain ]] && uri=$plain_uri
      for l in 0 100; do
        ms=$(CYCLONEDDS_URI=$uri mission "$work/t-$cfg-$l-$r" --loss "$l") || ms=failed
        local same=differs
        cmp -s "$work/tfly-$r/trajectory.csv" "$work/t-$cfg-$l-$r/trajectory.csv" && same=identical
        local rs cp
        rs=$(json "$work/t-$cfg-$l-$r/summary.json" "d['dds'].get('resends', 0)" 2>/dev/null || echo nan)
        cp=$(json "$work/t-$cfg-$l-$r/summary.json" "d['dds'].get('copied_ticks', 0)" 2>/dev/null || echo nan)
        echo "$cfg single-$l $ms $same $rs $cp" | tee -a "$work/targets.txt" | awk -v f="$fly_ms" '{printf "  round %s  %-8s terrain-30-popups loss %4.1f %%  %6s ms (%.2fx hexnav fly %s ms)  %s  %s ticks sent again, %s with copies\n", "'"$r"'", $1, substr($2, 8) / 10, $3, $3 / f, f, $4, $5, $6}'
      done
      local t2 t3 same=identical
      t2=$(date +%s%N)
      CYCLONEDDS_URI=$uri "$bin/hexnav" mission "$fleet" --seed 1 --out "$work/tf-$cfg-$r" --domain 93 >"$work/tf-$cfg-$r.log" 2>&1 || true
      t3=$(date +%s%N)
      ms=$(((t3 - t2) / 1000000))
      for d in "$work/tffly-$r"/vehicle-*; do cmp -s "$d/trajectory.csv" "$work/tf-$cfg-$r/$(basename "$d")/trajectory.csv" || same=DIFFER; done
      echo "$cfg fleet $ms $same 0" | tee -a "$work/targets.txt" | awk -v f="$ffly_ms" '{printf "  round %s  %-8s fleet-cross-4 lossless        %6s ms (%.2fx hexnav fly %s ms)  %s\n", "'"$r"'", $1, $3, $3 / f, f, $4}'
    done
  done
  python3 - "$work/targets.txt" <<'PY'
import statistics, sys
rows = [l.split() for l in open(sys.argv[1])]
def med(cfg, what):
    v = [float(r[2]) for r in rows if r[0] == cfg and r[1] == what and r[2] != "failed"]
    return statistics.median(v) if v else float("nan")
def ident(cfg, what):
    v = [r for r in rows if r[0] == cfg and r[1] == what]
    return f"{sum(r[3] == 'identical' for r in v)}/{len(v)} identical"
fly, ffly = med("fly", "single"), med("fly", "fleet")
print(f"hexnav fly median: terrain-30-popups {fly:.0f} ms, fleet-cross-4 {ffly:.0f} ms")
for cfg in ("builtin", "plain"):
    s0, s1, fl = med(cfg, "single-0"), med(cfg, "single-100"), med(cfg, "fleet")
    tgt = cfg == "plain"
    v = lambda ok: ("met" if ok else "NOT met")
    print(f"{cfg:8s} single vehicle lockstep {s0:.0f} ms = {s0 / fly:.2f}x hexnav fly" + (f" (target <= 3x: {v(s0 / fly <= 3)})" if tgt else "") + f", {ident(cfg, 'single-0')}")
    print(f"{cfg:8s} fleet-cross-4 lockstep  {fl:.0f} ms = {fl / ffly:.2f}x hexnav fly" + (f" (target <= 3x: {v(fl / ffly <= 3)})" if tgt else "") + f", {ident(cfg, 'fleet')}")
    print(f"{cfg:8s} 10 % loss               {s1:.0f} ms = {s1 / s0:.2f}x lossless (target <= 5x: {v(s1 / s0 <= 5)}), {ident(cfg, 'single-100')}")
PY
  echo "(load average: $(cut -d' ' -f1-3 /proc/loadavg))"
}

case $what in
  latency) latency ;;
  jitter) jitter "${2:-300}" ;;
  speed) speed ;;
  loss) loss "${2:-3}" ;;
  targets) targets "${2:-3}" ;;
  all) latency; echo; speed; echo; jitter "${2:-300}" ;;
  *) echo "usage: dds_bench.sh [--bin DIR] [--config builtin|plain] latency | jitter [SECONDS] | speed | loss [RUNS] | targets [RUNS] | all" >&2; exit 2 ;;
esac
