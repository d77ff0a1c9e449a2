#!/usr/bin/env bash
# One entry point for a fresh Debian 12 machine: installs what hexnav needs, configures,
# builds, then runs the main job or the test suite.
#
#   deploy/hexnav.sh run   [OUT_DIR]  plan the default scenario with ICACO, then fly it as the real
#                                     system: mission planner, executive and simulator as three
#                                     processes over DDS on loopback (summaries, JSON, CSV, pictures),
#                                     secured with DDS Security (HEXNAV_PLAIN=1: without)
#   deploy/hexnav.sh test             CI: three builds, each with its tests (docs/architecture.md#what-ci-runs):
#                                     ci (optimised, asserts on, warnings as errors) with the whole
#                                     suite; asan (ASan + UBSan) over the unit tests (not the
#                                     allocation counters); tsan with the tests that run threads.
#                                     Prints each stage's wall time; fails on the first failure.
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
  stages=()
  stage() {  # stage NAME COMMAND...: runs it, records its wall time
    local name=$1 t0=$SECONDS
    shift
    echo "== hexnav test: $name"
    "$@"
    stages+=("$(printf '%-12s %4d s' "$name" $((SECONDS - t0)))")
    echo "== hexnav test: $name done in $((SECONDS - t0)) s"
  }
  build() {  # build PRESET [TARGET...]
    local preset=$1 targets=()
    shift
    if (($#)); then targets=(--target "$@"); fi
    cmake --preset "$preset"
    cmake --build --preset "$preset" -j "$jobs" "${targets[@]}"
  }
  passed=0
  run_tests() {  # run_tests PRESET: its selection; counts what passed (ctest fails on any failure)
    local log
    log=$(mktemp)
    ctest --preset "$1" | tee "$log"
    local n
    n=$(sed -n 's/.*tests passed, 0 tests failed out of \([0-9]*\).*/\1/p' "$log" | tail -n1)
    rm -f "$log"
    if [[ -z $n || $n == 0 ]]; then
      echo "hexnav test: preset $1 ran no test" >&2
      return 1
    fi
    passed=$((passed + n))
  }
  t_all=$SECONDS
  # tests/web's test-only npm packages, exactly as its package-lock.json pins them.
  stage "npm ci" npm ci --prefix tests/web --no-audit --no-fund
  # tests/geo: the GeoJSON validator from npm that geo_plan_round_trip uses (pinned by its lockfile).
  stage "npm geo" npm ci --prefix tests/geo --no-audit --no-fund
  stage "ci build" build ci
  stage "ci tests" run_tests ci
  stage "asan build" build asan tests_unit
  stage "asan tests" run_tests asan
  stage "tsan build" build tsan tests_concurrency
  stage "tsan tests" run_tests tsan
  echo "== hexnav test: stage wall times"
  printf '   %s\n' "${stages[@]}"
  echo "   total        $((SECONDS - t_all)) s"
  # The plain closing line over the three selections (a test can count in more than one).
  echo "hexnav-test: $passed passed, 0 failed"
else
  # Only what the run runs: the CLI and the three services (target hexnav_programs), not the
  # test suite or the benchmarks (docs/deploy.md#what-deployhexnavsh-run-builds).
  cmake --preset release
  cmake --build --preset release -j "$jobs" --target hexnav_programs
  out=${2:-out/default}
  mkdir -p "$out"
  scenario=sim/scenarios/terrain-30-popups.yaml
  build/release/bin/hexnav plan "$scenario" --json "$out/plan.json" --svg "$out/plan.svg"
  echo "wrote $out/plan.json and $out/plan.svg"
  echo
  # The flight system: hexnav-mission-planner, hexnav-executive and hexnav-sim as separate
  # processes over DDS, in lockstep (the trajectory `hexnav fly` gives with the same seed),
  # secured with DDS Security and throw-away credentials (docs/security.md); HEXNAV_PLAIN=1: plain.
  secure=(--secure)
  [[ ${HEXNAV_PLAIN:-0} == 1 ]] && secure=(--plain)
  build/release/bin/hexnav mission "$scenario" --out "$out" "${secure[@]}"
fi
