#!/usr/bin/env bash
# One entry point for a fresh Debian 12 machine: installs what hexnav needs, configures,
# builds, then runs the main job or the test suite.
#
#   deploy/hexnav.sh run   [OUT_DIR]  plan the default scenario with ICACO, then fly it as the real
#                                     system: mission planner, executive and simulator as three
#                                     processes over DDS on loopback (summaries, JSON, CSV, pictures)
#   deploy/hexnav.sh test             build with warnings as errors and run the whole test suite
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"

what=${1:-}
case "$what" in
  run|test) ;;
  *) echo "usage: deploy/hexnav.sh run [OUT_DIR] | test" >&2; exit 2 ;;
esac

deploy/install-deps.sh

# Every DDS participant started from here stays on loopback (deploy/cyclonedds-loopback.xml).
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$here/deploy/cyclonedds-loopback.xml}

jobs=$(nproc)
if [[ $what == test ]]; then
  cmake --preset ci
  cmake --build --preset ci -j "$jobs"
  ctest --preset ci
else
  cmake --preset release
  cmake --build --preset release -j "$jobs"
  out=${2:-out/default}
  mkdir -p "$out"
  scenario=sim/scenarios/terrain-30-popups.yaml
  build/release/bin/hexnav plan "$scenario" --json "$out/plan.json" --svg "$out/plan.svg"
  echo "wrote $out/plan.json and $out/plan.svg"
  echo
  # The flight system: hexnav-mission-planner, hexnav-executive and hexnav-sim as separate
  # processes over DDS, in lockstep (the trajectory `hexnav fly` gives with the same seed).
  build/release/bin/hexnav mission "$scenario" --out "$out"
fi
