#!/usr/bin/env bash
# `hexnav mission` shows the simulator's progress line (simulated time, distance to the goal,
# ETA) on a terminal and nothing of it otherwise (docs/cli.md#hexnav-mission). The terminal is
# script(1)'s pseudo-terminal; the same mission with stderr in a file must have no trace of it.
#   tests/dds/progress_tty_test.sh BIN_DIR SOURCE_DIR DOMAIN
set -euo pipefail
bin=${1:?}; src=${2:?}; domain=${3:?}
command -v script >/dev/null || { echo "progress_tty_test: no script(1) (util-linux): skipped"; exit 77; }
work=$(mktemp -d /tmp/hexnav-progress-XXXXXX)
trap 'rm -rf "$work"' EXIT
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$src/deploy/cyclonedds-loopback.xml}
export HEXNAV_PLAIN=1  # not a security test: plain, asked for (docs/security.md#fail-closed)
scenario=$src/sim/scenarios/u-trap-20.yaml

# On a terminal: stdout and stderr both go to the pty, script records them in the typescript.
script -qec "$(printf '%q ' "$bin/hexnav" mission "$scenario" --out "$work/tty" --domain "$domain")" "$work/typescript" \
  >/dev/null </dev/null || { cat "$work/typescript"; echo "progress_tty_test: FAILED: the mission on a terminal failed"; exit 1; }
grep -q 'hexnav-sim: t [0-9.]* s simulated' "$work/typescript" ||
  { cat -v "$work/typescript" | tail -n 40; echo "progress_tty_test: FAILED: no progress line on the terminal"; exit 1; }
grep -q 'm to the goal ([0-9]*% flown), ETA' "$work/typescript" ||
  { cat -v "$work/typescript" | tail -n 40; echo "progress_tty_test: FAILED: the progress line has no distance or ETA"; exit 1; }
# The line rewrites itself (carriage return + erase), and is erased before the summary.
grep -q $'\r\033\\[Khexnav-sim: t ' "$work/typescript" || { echo "progress_tty_test: FAILED: the line does not rewrite itself"; exit 1; }

# Not a terminal: the same mission, no trace of the line in either stream.
"$bin/hexnav" mission "$scenario" --out "$work/pipe" --domain "$domain" >"$work/out.txt" 2>"$work/err.txt" </dev/null ||
  { cat "$work/err.txt"; echo "progress_tty_test: FAILED: the mission without a terminal failed"; exit 1; }
if grep -q -e 'ETA' -e $'\r' -e $'\033' "$work/out.txt" "$work/err.txt"; then
  echo "progress_tty_test: FAILED: progress output without a terminal"; exit 1
fi
echo "progress_tty_test: OK"
