#!/usr/bin/env bash
# Makes docs/geo/'s pictures of the QGroundControl round trip (docs/scenarios.md#qgroundcontrol-plans):
# imports sim/scenarios/geo-duebendorf.plan, flies it, exports it, copies hexnav's own flight.svg
# (sim/viz) and a headless-chromium screenshot of the exported GeoJSON drawn by draw-geojson.html.
# Usage: docs/geo/render.sh BIN_DIR   (needs chromium)
set -euo pipefail
bin=$1
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bin/hexnav" import plan "$root/sim/scenarios/geo-duebendorf.plan" --spacing 100 --out "$work/geo-duebendorf.yaml"
"$bin/hexnav" fly "$work/geo-duebendorf.yaml" --out "$work/fly" > /dev/null
"$bin/hexnav" export "$work/geo-duebendorf.yaml" --flight "$work/fly" --out "$work/export" > /dev/null
cp "$work/fly/flight.svg" "$here/duebendorf-flight.svg"
cp "$here/draw-geojson.html" "$work/export/"
chromium --headless --no-sandbox --disable-gpu --allow-file-access-from-files --hide-scrollbars \
  --window-size=900,700 --virtual-time-budget=5000 --screenshot="$here/duebendorf-geojson.png" \
  "file://$work/export/draw-geojson.html?file=mission.geojson" 2>/dev/null
echo "wrote $here/duebendorf-flight.svg, $here/duebendorf-geojson.png"
