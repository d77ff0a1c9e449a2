#!/usr/bin/env bash
# tests/web: the checks by code nobody at hexnav wrote (docs/recording.md#tests, docs/bridge.md#tests).
#   run_test.sh mcap   BIN_DIR SOURCE_DIR DOMAIN   hexnav fly/mission --record, read by @mcap/core + omgidl
#   run_test.sh bridge BIN_DIR SOURCE_DIR DOMAIN   hexnav-bridge during a lockstep mission (ws-protocol client)
#   run_test.sh page   BIN_DIR SOURCE_DIR DOMAIN   the bridge's page in headless Chromium
#   run_test.sh secured BIN_DIR SOURCE_DIR DOMAIN  the observer-role bridge beside a secured mission
# The npm packages come from tests/web/package-lock.json (`npm ci` there; deploy/hexnav.sh test does
# it); without them the test is skipped (77) saying so.
set -euo pipefail
mode=$1 bin=$2 src=$3 domain=$4
web=$src/tests/web
if [[ ! -d $web/node_modules/@mcap/core ]]; then
  echo "tests/web: npm packages missing: run (cd tests/web && npm ci) (deploy/hexnav.sh test does)" >&2
  exit 77
fi
work=$(mktemp -d "${TMPDIR:-/tmp}/hexnav-web-$mode-XXXXXX")
trap 'rm -rf "$work"' EXIT
export CYCLONEDDS_URI="file://$src/deploy/cyclonedds-loopback.xml"
# Plain, asked for explicitly (the services and hexnav mission fail closed): all but the secured mode.
if [[ $mode == secured ]]; then unset HEXNAV_PLAIN; else export HEXNAV_PLAIN=1; fi
scenario=$src/sim/scenarios/terrain-20-popups.yaml
case $mode in
  mcap)
    "$bin/hexnav" fly "$scenario" --out "$work/fly" --record "$work/fly.mcap" > "$work/fly.txt"
    "$bin/hexnav" mission "$scenario" --out "$work/mission" --domain "$domain" --timeout 300 --record "$work/mission.mcap" \
      > "$work/mission.txt"
    HEXNAV_FLY_MCAP=$work/fly.mcap HEXNAV_FLY_TRAJECTORY=$work/fly/trajectory.csv \
    HEXNAV_MISSION_MCAP=$work/mission.mcap HEXNAV_MISSION_TRAJECTORY=$work/mission/trajectory.csv \
      node --test "$web/mcap.test.js"
    ;;
  bridge)
    "$bin/hexnav" fly "$scenario" --out "$work/fly" > "$work/fly.txt"
    HEXNAV_BIN=$bin HEXNAV_SCENARIO=$scenario HEXNAV_DOMAIN=$domain HEXNAV_WORK=$work \
    HEXNAV_FLY_TRAJECTORY=$work/fly/trajectory.csv node --test "$web/bridge.test.js"
    ;;
  secured)
    "$bin/hexnav" fly "$scenario" --out "$work/fly" > "$work/fly.txt"
    "$bin/hexnav-make-credentials" --out "$work/cred" --days 1 --quiet --roles "mission-planner executive-1 sim-1 observer"
    HEXNAV_BIN=$bin HEXNAV_SCENARIO=$scenario HEXNAV_DOMAIN=$domain HEXNAV_WORK=$work HEXNAV_CREDENTIALS=$work/cred \
      node --test "$web/bridge_secured.test.js"
    ;;
  page)
    [[ -x ${HEXNAV_CHROMIUM:-/usr/bin/chromium} ]] || { echo "tests/web: no Chromium at ${HEXNAV_CHROMIUM:-/usr/bin/chromium}" >&2; exit 77; }
    HEXNAV_BIN=$bin HEXNAV_SCENARIO=$scenario HEXNAV_DOMAIN=$domain HEXNAV_WORK=$work \
    HEXNAV_SCREENSHOT=${HEXNAV_SCREENSHOT:-$bin/../web-page.png} node --test "$web/page.test.js"
    ;;
  *)
    echo "run_test.sh: unknown mode $mode" >&2
    exit 2
    ;;
esac
