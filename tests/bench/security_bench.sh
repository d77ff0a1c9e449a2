#!/usr/bin/env bash
# DDS Security's cost (docs/dds.md#benchmarks, docs/security.md#what-it-costs): secured vs plain in
# the same run, interleaved so both see the same machine load. Prints numbers; asserts nothing.
#
#   tests/bench/security_bench.sh [--bin DIR] [--runs N] [--rtps KIND] [--streams KIND]
#
# ddsperf  ping/pong round trip (10 s per run), plain and with the ddsperf role's credentials
# mission  lockstep terrain-30-popups (`hexnav mission`, credentials made beforehand): wall time,
#          start-up included, and the state-to-command latency p50/p99 the simulator measures
# --rtps / --streams choose the governance to measure (make-credentials.sh's
# HEXNAV_RTPS_PROTECTION, HEXNAV_STREAM_PROTECTION: rtps_protection_kind, and the data protection
# of vehicle_state, velocity_command, sim_clock). Default: the shipped governance.
# Targets (issue): secured latency p50 within 1.5x of plain, mission wall time within 1.5x.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bin=$here/build/release/bin
runs=5
while (($#)); do
  case $1 in
    --bin) bin=${2:?}; shift 2 ;;
    --runs) runs=${2:?}; shift 2 ;;
    --rtps) export HEXNAV_RTPS_PROTECTION=${2:?}; shift 2 ;;
    --streams) export HEXNAV_STREAM_PROTECTION=${2:?}; shift 2 ;;
    *) echo "usage: security_bench.sh [--bin DIR] [--runs N] [--rtps KIND] [--streams KIND]" >&2; exit 2 ;;
  esac
done
loopback=$here/deploy/cyclonedds-loopback.xml
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$loopback}
# Plain runs are asked for explicitly (hexnav mission and the services refuse to run plain
# otherwise: docs/security.md#fail-closed); --secure / --security still run secured.
export HEXNAV_PLAIN=1
# --rtps NONE (a measured alternative): the credentials script and the services refuse that
# governance unless told this is a benchmark.
export HEXNAV_ALLOW_RTPS_NONE=1
scenario=$here/sim/scenarios/terrain-30-popups.yaml
work=$(mktemp -d /tmp/hexnav-secbench-XXXXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT

"$here/deploy/security/make-credentials.sh" --out "$work/cred" --quiet --roles "mission-planner executive-1 sim-1 ddsperf"
grep -o '<rtps_protection_kind>[A-Z]*' "$work/cred/governance.xml" | sed 's/<rtps_protection_kind>/governance: rtps_protection_kind /'
echo "governance: data_protection_kind $(grep -A8 'hexnav/vehicle_state<' "$work/cred/governance.xml" | grep -o 'data_protection_kind>[A-Z]*' | head -n1 | cut -d'>' -f2) for the 10 Hz streams, ENCRYPT for the rest"

# ddsperf's config: the loopback settings plus the ddsperf role's Domain/Security.
d=$work/cred/ddsperf
sed "s#</Discovery>#</Discovery>\n    <Security>\n      <Authentication><IdentityCA>file:$d/identity_ca.pem</IdentityCA><IdentityCertificate>file:$d/identity.pem</IdentityCertificate><PrivateKey>file:$d/identity_key.pem</PrivateKey></Authentication>\n      <AccessControl><Governance>file:$d/governance.p7s</Governance><PermissionsCA>file:$d/permissions_ca.pem</PermissionsCA><Permissions>file:$d/permissions.p7s</Permissions></AccessControl>\n      <Cryptographic/>\n    </Security>#" \
  "$loopback" > "$work/secure.xml"

ddsperf_rtt() {  # ddsperf_rtt URI: "p50 p99" (us), medians of the per-second figures, first second dropped
  CYCLONEDDS_URI=$1 ddsperf -i 93 -D 12 pong >"$work/pong.log" 2>&1 & local pong=$!
  pids+=("$pong")
  sleep 0.5
  CYCLONEDDS_URI=$1 ddsperf -i 93 -D 10 ping >"$work/ping.log" 2>&1 || true
  kill "$pong" 2>/dev/null || true
  wait "$pong" 2>/dev/null || true
  python3 - "$work/ping.log" <<'PY'
import re, statistics, sys
med, p99 = [], []
for line in open(sys.argv[1]):
    m = re.search(r"50% ([0-9.]+)us .* 99% ([0-9.]+)us", line)
    if m:
        med.append(float(m.group(1))); p99.append(float(m.group(2)))
med, p99 = med[1:] or med, p99[1:] or p99
print(f"{statistics.median(med):.1f} {statistics.median(p99):.1f}" if med else "nan nan")
PY
}

mission() {  # mission OUT [args]: "wall_ms p50_us p99_us identical"
  local out=$1 t0 t1
  shift
  t0=$(date +%s%N)
  "$bin/hexnav" mission "$scenario" --seed 1 --out "$out" --domain 94 "$@" >"$out.log" 2>&1 || true
  t1=$(date +%s%N)
  python3 - "$out/summary.json" $(((t1 - t0) / 1000000)) <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
print(sys.argv[2], round(d['dds']['latency_us']['p50'], 1), round(d['dds']['latency_us']['p99'], 1))
PY
}

"$bin/hexnav" fly "$scenario" --seed 1 --out "$work/fly" >/dev/null 2>&1 || true
: > "$work/rows"
for ((i = 1; i <= runs; i++)); do
  read -r p50 p99 < <(ddsperf_rtt "file://$loopback")
  read -r s50 s99 < <(ddsperf_rtt "file://$work/secure.xml")
  read -r pw pl50 pl99 < <(mission "$work/plain")
  read -r sw sl50 sl99 < <(mission "$work/secure" --secure "$work/cred")
  same=$(cmp -s "$work/fly/trajectory.csv" "$work/secure/trajectory.csv" && echo yes || echo NO)
  echo "run $i: ddsperf p50 $p50/$s50 us, p99 $p99/$s99 us; mission wall $pw/$sw ms, state->command p50 $pl50/$sl50 us, p99 $pl99/$sl99 us (plain/secured); secured = hexnav fly: $same"
  echo "$p50 $s50 $p99 $s99 $pw $sw $pl50 $sl50 $pl99 $sl99" >> "$work/rows"
done
python3 - "$work/rows" <<'PY'
import statistics, sys
rows = [list(map(float, l.split())) for l in open(sys.argv[1]) if l.strip()]
col = lambda i: statistics.median(r[i] for r in rows)
names = ["ddsperf round trip p50 (us)", "ddsperf round trip p99 (us)", "lockstep mission wall (ms)",
         "state->command p50 (us)", "state->command p99 (us)"]
# Per-run ratios too: on a loaded machine a run's plain and secured halves share its load.
ratio = lambda i: statistics.median(r[2 * i + 1] / r[2 * i] for r in rows)
print(f"== medians of {len(rows)} interleaved runs: plain, secured, ratio of medians, median of per-run ratios")
for k, n in enumerate(names):
    a, b = col(2 * k), col(2 * k + 1)
    print(f"{n:30s} {a:9.1f} {b:9.1f}  {b / a:5.2f}x  {ratio(k):5.2f}x")
lat, wall = ratio(3), ratio(2)
print(f"target (per-run ratios) latency p50 within 1.5x: {'met' if lat <= 1.5 else 'NOT met'} ({lat:.2f}x); "
      f"mission within 1.5x: {'met' if wall <= 1.5 else 'NOT met'} ({wall:.2f}x)")
PY
