#!/usr/bin/env bash
# hexnav-bridge's figures (docs/bridge.md#benchmarks). Prints numbers, asserts nothing.
#   tests/bench/bridge_bench.sh [--bin DIR] [--domain N] [--runs N]
#   1. DDS sample -> WebSocket frame latency, 8 vehicles at 10 Hz, 3 clients of @foxglove/ws-protocol
#      (hexnav_bench_bridge_feed stamps each VehicleState with the wall clock), and the bridge's CPU;
#   2. the executive's cycle p99 in a lockstep terrain-30-popups mission without and with a bridge
#      (and a client subscribed to everything), alternating, --runs each;
#   3. MCAP bytes per simulated hour (hexnav mission --record, the same mission).
# Run it in a network namespace beside other work (ip netns exec NS ...). Needs tests/web's npm ci.
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
bin=$here/build/release/bin domain=160 runs=2
while (($#)); do
  case $1 in
    --bin) bin=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    *) echo "bridge_bench: unknown argument $1" >&2; exit 2 ;;
  esac
done
export CYCLONEDDS_URI="file://$here/deploy/cyclonedds-loopback.xml"
# Plain, asked for explicitly (the services fail closed: docs/security.md#fail-closed).
export HEXNAV_PLAIN=1
work=$(mktemp -d /tmp/hexnav-bridge-bench-XXXXXX)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; rm -rf "$work"; }
trap cleanup EXIT

start_bridge() {  # start_bridge LOG ARGS...: sets bridge_pid and port
  local log=$1; shift
  "$bin/hexnav-bridge" --port 0 --domain "$domain" "$@" >"$log" 2>&1 &
  bridge_pid=$!; pids+=("$bridge_pid")
  for _ in $(seq 100); do
    port=$(sed -n 's#.*ws://[0-9.]*:\([0-9]*\).*#\1#p' "$log" | head -n1)
    [[ -n $port ]] && return 0
    sleep 0.1
  done
  cat "$log"; echo "bridge_bench: the bridge did not start" >&2; exit 1
}
cpu_ticks() { awk '{print $14 + $15}' "/proc/$1/stat"; }

echo "== 1. latency: 8 vehicles at 10 Hz, 3 clients, 30 s"
start_bridge "$work/bridge1.log" --status-period 0
(cd "$here/tests/web" && node bench_client.js "$port" 3 34) >"$work/clients.txt" &
cpid=$!; pids+=("$cpid")
sleep 2
c0=$(cpu_ticks "$bridge_pid"); t0=$(date +%s.%N)
"$bin/hexnav_bench_bridge_feed" 8 10 30 "$domain"
c1=$(cpu_ticks "$bridge_pid"); t1=$(date +%s.%N)
wait "$cpid"
cat "$work/clients.txt"
awk -v c0="$c0" -v c1="$c1" -v t0="$t0" -v t1="$t1" -v hz="$(getconf CLK_TCK)" \
  'BEGIN { printf "bridge CPU: %.2f %% of one core over %.1f s (%d ticks)\n", 100 * (c1 - c0) / hz / (t1 - t0), t1 - t0, c1 - c0 }'
kill "$bridge_pid"; wait "$bridge_pid" 2>/dev/null || true

echo "== 2. executive cycle, lockstep terrain-30-popups, without / with the bridge"
scenario=$here/sim/scenarios/terrain-30-popups.yaml
for r in $(seq "$runs"); do
  for mode in without with; do
    if [[ $mode == with ]]; then
      start_bridge "$work/bridge2.log" --status-period 0
      (cd "$here/tests/web" && node -e "
        import('./lib/bridge.js').then(async ({ connectClient }) => { await connectClient($port, null).ready; setTimeout(() => process.exit(0), 120000); });
      ") &
      npid=$!; pids+=("$npid"); sleep 1
    fi
    "$bin/hexnav" mission "$scenario" --domain "$domain" --out "$work/m-$mode" >"$work/m-$mode.txt" 2>&1
    echo "run $r, $mode bridge: $(grep -o 'executive .*cycles, p50 [0-9.]* us, p99 [0-9.]* us' "$work/m-$mode.txt"); $(grep -o 'simulated .*' "$work/m-$mode.txt")"
    if [[ $mode == with ]]; then kill "$npid" "$bridge_pid" 2>/dev/null || true; wait "$bridge_pid" 2>/dev/null || true; fi
  done
done

echo "== 3. MCAP bytes per simulated hour"
"$bin/hexnav" mission "$scenario" --domain "$domain" --out "$work/rec" --record "$work/rec.mcap" >"$work/rec.txt" 2>&1
sim_s=$(sed -n 's/.*"total_time_s": *\([0-9.]*\).*/\1/p' "$work/rec/summary.json" | head -n1)
bytes=$(stat -c %s "$work/rec.mcap")
awk -v b="$bytes" -v s="$sim_s" 'BEGIN { printf "hexnav mission --record terrain-30-popups: %d bytes for %.1f s simulated: %.1f MB per simulated hour\n", b, s, b / s * 3600 / 1e6 }'
"$bin/hexnav" fly "$scenario" --out "$work/fly" --record "$work/fly.mcap" >/dev/null
bytes=$(stat -c %s "$work/fly.mcap")
awk -v b="$bytes" -v s="$sim_s" 'BEGIN { printf "hexnav fly --record terrain-30-popups: %d bytes: %.1f MB per simulated hour\n", b, b / s * 3600 / 1e6 }'
