#!/usr/bin/env bash
# A QGroundControl plan through hexnav end to end (docs/scenarios.md#qgroundcontrol-plans):
# hexnav import plan -> hexnav fly (must reach the goal with 0 violations: exit 0) -> hexnav export,
# then the node tests here check the GeoJSON (RFC 7946, @placemarkio/check-geojson; [lon, lat],
# right-hand rule, the trajectory inside the flight area and outside the obstacles).
# Usage: tests/geo/run.sh BIN_DIR SOURCE_DIR. Exit 77 (skipped) when node or the npm packages
# are missing (deploy/hexnav.sh test runs `npm ci` here first).
set -euo pipefail
bin=$1
src=$2
here=$src/tests/geo
if ! command -v node >/dev/null || [[ ! -d $here/node_modules/@placemarkio/check-geojson ]]; then
  echo "geo_plan_round_trip: skipped: node or tests/geo/node_modules missing (run: npm ci --prefix tests/geo)"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bin/hexnav" import plan "$src/sim/scenarios/geo-duebendorf.plan" --spacing 100 --out "$work/imported.yaml" --name imported
"$bin/hexnav" fly "$work/imported.yaml" --out "$work/fly" > "$work/fly.txt" || { cat "$work/fly.txt"; echo "the flight of the imported plan failed" >&2; exit 1; }
"$bin/hexnav" export "$work/imported.yaml" --flight "$work/fly" --out "$work/export"
cp "$src/sim/scenarios/geo-duebendorf.plan" "$work/export/source.plan"
HEXNAV_GEO_DIR=$work/export node --test "$here/"
