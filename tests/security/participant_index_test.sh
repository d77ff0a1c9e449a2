#!/usr/bin/env bash
# Participant-index exhaustion (docs/security.md#an-attacker-holding-one-valid-key): with the
# loopback config's 32 automatic participant indices per domain and host, 32 local processes
# holding a participant on the domain (strangers: plain ddsperf, no credentials) make a
# service's participant creation fail. What happens, exactly: the service exits 1 with
# "DDS set-up failed: ..." (not a hang, not a crash); once one stranger leaves, it starts.
#
#   tests/security/participant_index_test.sh BIN_DIR SOURCE_DIR DOMAIN
set -euo pipefail
bin=${1:?usage: participant_index_test.sh BIN_DIR SOURCE_DIR DOMAIN}
src=${2:?}
domain=${3:?}
work=$(mktemp -d /tmp/hexnav-pidx-test-XXXXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "participant_index_test: FAILED: $*"; exit 1; }
export CYCLONEDDS_URI=file://$src/deploy/cyclonedds-loopback.xml
export HEXNAV_PLAIN=1
max=$(sed -n 's:.*<MaxAutoParticipantIndex>\([0-9]*\)</MaxAutoParticipantIndex>.*:\1:p' "$src/deploy/cyclonedds-loopback.xml")
[[ -n $max ]] || fail "no MaxAutoParticipantIndex in the loopback config"

start() { "$bin/hexnav-executive" --domain "$domain" --lockstep --rt-priority 0 --no-mlock --exit-after 0.5 > "$work/exec.log" 2>&1; }

# The strangers: one participant per process (indices are per process and domain). slot[i] is
# stranger i's process; pids every process started (for the clean-up).
slot=()
stranger() {
  ddsperf -i "$domain" -D 120 sub > "$work/stranger-$1.log" 2>&1 &
  slot[$1]=$!
  pids+=($!)
}
for ((i = 0; i < max; ++i)); do stranger "$i"; done
# Until every index is taken (an observable: the executive cannot create its participant). A
# stranger still starting when the executive held an index found none and exited (a loaded
# machine starts 32 processes slowly): it is started again, so the strangers end up with all of them.
deadline=$((SECONDS + 60))
st=0
respawned=0
while :; do
  for ((i = 0; i < max; ++i)); do
    if ! kill -0 "${slot[$i]}" 2>/dev/null; then
      wait "${slot[$i]}" 2>/dev/null || true
      stranger "$i"
      respawned=$((respawned + 1))
    fi
  done
  st=0
  start || st=$?
  ((st != 0)) && break
  ((SECONDS < deadline)) || fail "the executive still starts with $max strangers on the domain"
  sleep 0.2
done
[[ $st == 1 ]] || fail "exit status $st, not 1 (DDS set-up failed): $(cat "$work/exec.log")"
grep -q "DDS set-up failed" "$work/exec.log" || fail "no 'DDS set-up failed' in: $(cat "$work/exec.log")"
echo "participant_index_test: with $max strangers ($respawned started again): $(grep -o 'DDS set-up failed.*' "$work/exec.log" | head -n1)"
# One stranger leaves: its index is free again and the service starts.
kill "${slot[0]}"
wait "${slot[0]}" 2>/dev/null || true
deadline=$((SECONDS + 60))
until start; do
  ((SECONDS < deadline)) || fail "the executive does not start after a stranger left: $(cat "$work/exec.log")"
  sleep 0.2
done
echo "participant_index_test: OK: $max local strangers exhaust the indices, the service exits 1 saying so; one leaves and it starts"
