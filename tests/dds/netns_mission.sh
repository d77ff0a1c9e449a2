#!/usr/bin/env bash
# The three services on three "hosts": network namespaces with their own addresses on a bridge
# (itself in a namespace). Each host is installed the way docs/deploy.md says, with
# deploy/install-services.sh --root (staged) --multihost eth0 <the three addresses> <its role>,
# and runs from that install with its own /etc/hexnav/cyclonedds.xml. Flies a lockstep mission and checks it reached the goal with the
# trajectory `hexnav fly` gives; then removes the network under planner and executive and checks
# they still stop on SIGTERM. Needs root (ip netns); exits 77 (CTest: skipped) without it.
#
# --secure: the same, secured (docs/security.md): credentials from make-credentials.sh, installed
# per host with install-services.sh --security, each service started with its role's directory.
#
#   tests/dds/netns_mission.sh [--secure] BIN_DIR SOURCE_DIR [SCENARIO]
set -euo pipefail

secure=0
if [[ ${1:-} == --secure ]]; then secure=1; shift; fi
bin=${1:?usage: netns_mission.sh [--secure] BIN_DIR SOURCE_DIR [SCENARIO]}
src=${2:?usage: netns_mission.sh [--secure] BIN_DIR SOURCE_DIR [SCENARIO]}
scenario=${3:-$src/sim/scenarios/u-trap-20.yaml}

if ((EUID != 0)); then echo "netns_mission: SKIPPED: needs root for ip netns"; exit 77; fi
if ! command -v ip >/dev/null; then echo "netns_mission: SKIPPED: no ip command (iproute2)"; exit 77; fi

tag=hx$$
work=$(mktemp -d /tmp/hexnav-netns-XXXXXX)
hosts=(planner executive sim)
declare -A cred_role=([planner]=mission-planner [executive]=executive-1 [sim]=sim-1)
install_security=()
if ((secure)); then
  "$src/deploy/security/make-credentials.sh" --out "$work/cred" --quiet --roles "mission-planner executive-1 sim-1"
  install_security=(--security "$work/cred")
fi
declare -A addr=([planner]=10.231.7.1 [executive]=10.231.7.2 [sim]=10.231.7.3)
pids=()

cleanup() {
  local rc=$?
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  for h in "${hosts[@]}" br; do ip netns del "$tag-$h" 2>/dev/null || true; done
  if ((rc != 0)); then
    for f in "$work"/*.log; do echo "---- $f"; tail -n 30 "$f"; done
  fi
  rm -rf "$work"
  exit "$rc"
}
trap cleanup EXIT

ip netns add "$tag-br"
ip netns exec "$tag-br" ip link add br0 type bridge
ip netns exec "$tag-br" ip link set br0 up
for h in "${hosts[@]}"; do
  ns=$tag-$h
  ip netns add "$ns"
  ip netns exec "$ns" ip link set lo up
  ip link add eth0 netns "$ns" type veth peer name "p-$h" netns "$tag-br"
  ip netns exec "$ns" ip addr add "${addr[$h]}/24" dev eth0
  ip netns exec "$ns" ip link set eth0 up
  ip netns exec "$tag-br" ip link set "p-$h" master br0
  ip netns exec "$tag-br" ip link set "p-$h" up
  role=$h
  "$src/deploy/install-services.sh" --build "$(dirname "$bin")" --root "$work/$h" "${install_security[@]}" \
    --multihost eth0 "${addr[planner]}" "${addr[executive]}" "${addr[sim]}" "$role" >"$work/install-$h.log"
done
echo "netns_mission: hosts ${addr[planner]} (planner) ${addr[executive]} (executive) ${addr[sim]} (sim), bridge in $tag-br"

run_in() {  # run_in HOST LOG EXE ARGS...: the host's installed EXE, in its namespace, with its config
  local h=$1 log=$2 exe=$3; shift 3
  local sec=()
  if ((secure)); then sec=(--security "$work/$h/etc/hexnav/security/${cred_role[$h]}"); else sec=(--plain); fi
  # exec: in a background job the service itself is then the job, so cleanup's kill reaches it
  # (and not only a subshell whose child would live on in the namespace).
  exec ip netns exec "$tag-$h" env CYCLONEDDS_URI="file://$work/$h/etc/hexnav/cyclonedds.xml" \
    "$work/$h/usr/local/bin/$exe" "$@" "${sec[@]}" >"$log" 2>&1
}

run_in planner "$work/planner.log" hexnav-mission-planner --domain 7 & pids+=($!)
run_in executive "$work/executive.log" hexnav-executive --domain 7 --lockstep --rt-priority 0 --no-mlock & pids+=($!)
set +e
(run_in sim "$work/sim.log" hexnav-sim "$scenario" --domain 7 --seed 1 --out "$work/mission" --start-timeout 60)  # a subshell: run_in execs
status=$?
set -e
cat "$work/sim.log"
if ((status != 0)); then echo "netns_mission: FAILED: hexnav-sim exited $status"; exit 1; fi

# The same mission offline (no DDS at all) must fly the same trajectory.
"$bin/hexnav" fly "$scenario" --seed 1 --out "$work/fly" >"$work/fly.log" 2>&1 || true
if ! cmp -s "$work/mission/trajectory.csv" "$work/fly/trajectory.csv"; then
  echo "netns_mission: FAILED: the three-host trajectory differs from hexnav fly's"; exit 1
fi
grep -q '"reached": true' "$work/mission/summary.json" || { echo "netns_mission: FAILED: goal not reached"; exit 1; }
if ((secure)); then
  for h in "${hosts[@]}"; do
    grep -q "secured: DDS Security as O=hexnav,CN=${cred_role[$h]}" "$work/$h.log" ||
      { echo "netns_mission: FAILED: $h did not run secured as ${cred_role[$h]}"; exit 1; }
  done
  echo "netns_mission: OK: all three ran secured (DDS Security, one role each)"
fi
echo "netns_mission: OK: three hosts flew $(basename "$scenario") to the goal, trajectory identical to hexnav fly"

# Told to stop, a service stops even when the network under it is gone (Cyclone's teardown can
# wait for ever then; the services' exit watchdog ends them): remove the bridge, then SIGTERM.
ip netns del "$tag-br"
kill -TERM "${pids[@]}"
for i in $(seq 1 100); do
  alive=0
  for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
  ((alive)) || break
  sleep 0.2
done
if ((alive)); then echo "netns_mission: FAILED: planner or executive still running 20 s after SIGTERM with the network gone"; exit 1; fi
grep -h "shutdown did not finish\|stopping\|stopped" "$work/planner.log" "$work/executive.log" | sed 's/^/netns_mission: /'
echo "netns_mission: OK: planner and executive stopped on SIGTERM with their network gone"
