#!/usr/bin/env bash
# The Debian packages of a built tree (cmake/hexnav_install.cmake, docs/deploy.md#the-debian-package):
#  1. cpack builds hexnav_*.deb and hexnav-dev_*.deb from BUILD_DIR (installs nothing on this host);
#  2. their contents (dpkg-deb -c) hold what the issue lists, and nothing of the test suite;
#     the control data names the conffiles, the postinst creates the user, Depends has the
#     Debian runtime packages;
#  3. both unpack (dpkg-deb -x) into a staging root, where `hexnav plan` plans a library
#     scenario, every service answers --help, every packaged unit's ExecStart names a binary
#     and a scenario directory that exist in the root, and install-services.sh --config-only
#     writes a multi-host config over the package's;
#  4. examples/monitor configures and builds against the staged root (CMAKE_PREFIX_PATH), only
#     through find_package(hexnav), and its binary runs;
# CTest `package_deb`.
#  5. the monitor watches a lockstep mission flown by the staged binaries and prints its lines.
#   tests/package/package_test.sh BUILD_DIR SOURCE_DIR DOMAIN
set -euo pipefail
build=$(cd "${1:?BUILD_DIR}" && pwd)
src=$(cd "${2:?SOURCE_DIR}" && pwd)
domain=${3:?DOMAIN}
work=$(mktemp -d /tmp/hexnav-package-XXXXXX)
monitor=
trap '[[ -n $monitor ]] && kill "$monitor" 2>/dev/null; rm -rf "$work"' EXIT
fail() { echo "package_test: FAILED: $*" >&2; exit 1; }

# 1. Packages.
cpack --config "$build/CPackConfig.cmake" -B "$work/deb" >"$work/cpack.log" 2>&1 || { cat "$work/cpack.log"; fail "cpack"; }
rt=$(ls "$work"/deb/hexnav_*.deb 2>/dev/null) || fail "no hexnav_*.deb in $work/deb"
dev=$(ls "$work"/deb/hexnav-dev_*.deb 2>/dev/null) || fail "no hexnav-dev_*.deb in $work/deb"
echo "package_test: $(basename "$rt") $(stat -c %s "$rt") bytes, $(basename "$dev") $(stat -c %s "$dev") bytes"

# 2. Contents.
dpkg-deb -c "$rt" | awk '{print $6}' | sed 's#^\./#/#' >"$work/rt.list"
dpkg-deb -c "$dev" | awk '{print $6}' | sed 's#^\./#/#' >"$work/dev.list"
want_rt=(
  /usr/bin/hexnav /usr/bin/hexnav-mission-planner /usr/bin/hexnav-executive /usr/bin/hexnav-sim
  /usr/bin/hexnav-bridge /usr/bin/hexnav-make-credentials /usr/lib/systemd/system/hexnav-bridge.service
  /usr/lib/systemd/system/hexnav-mission-planner.service /usr/lib/systemd/system/hexnav-executive.service
  /usr/lib/systemd/system/hexnav-sim@.service
  /etc/hexnav/hexnav.env /etc/hexnav/cyclonedds.xml
  /usr/share/hexnav/cyclonedds-loopback.xml /usr/share/hexnav/cyclonedds-multihost.xml
  /usr/share/hexnav/scenarios/terrain-30-popups.yaml /usr/share/hexnav/scenarios/u-trap-20.yaml
  /usr/share/doc/hexnav/README.md /usr/share/doc/hexnav/docs/deploy.md
)
for f in "${want_rt[@]}"; do grep -qx "$f" "$work/rt.list" || fail "$(basename "$rt") lacks $f"; done
want_dev=(
  /usr/include/hexnav/msgs/vehicle_state.h /usr/include/hexnav/msgs/executive_status.h
  /usr/include/hexnav/dds/endpoint.hpp /usr/include/hexnav/dds/topics.hpp /usr/include/hexnav/common/scenario.hpp /usr/include/hexnav/common/scenario_file.hpp
  /usr/share/hexnav/idl/vehicle_state.idl /usr/share/doc/hexnav-dev/examples/monitor/monitor.cpp
)
for f in "${want_dev[@]}"; do grep -qx "$f" "$work/dev.list" || fail "$(basename "$dev") lacks $f"; done
for lib in libhexnav_msgs.a libhexnav_dds.a libhexnav_common.a libhexnav_scenario_file.a cmake/hexnav/hexnavConfig.cmake cmake/hexnav/hexnavTargets.cmake; do
  grep -qE "^/usr/lib/([^/]+/)?$lib\$" "$work/dev.list" || fail "$(basename "$dev") lacks /usr/lib/.../$lib"
done
# Nothing of the test suite, the benchmarks or the build tree.
if grep -E '_tests?$|hexnav_bench|/build/|CMakeFiles' "$work/rt.list" "$work/dev.list"; then fail "test, benchmark or build files packaged"; fi
# Every file of the runtime package is under /usr or /etc/hexnav.
if grep -vE '^/(usr(/.*)?|etc(/hexnav(/.*)?)?/?|/?)$' "$work/rt.list"; then fail "files outside /usr and /etc/hexnav"; fi

dpkg-deb -e "$rt" "$work/ctrl"
for f in /etc/hexnav/hexnav.env /etc/hexnav/cyclonedds.xml; do
  grep -qx "$f" "$work/ctrl/conffiles" || fail "$f is not a conffile"
done
grep -q 'useradd --system' "$work/ctrl/postinst" || fail "postinst does not create the service user"
[[ -x $work/ctrl/postinst ]] || fail "postinst not executable"
sh -n "$work/ctrl/postinst" && sh -n "$work/ctrl/prerm" && sh -n "$work/ctrl/postrm" || fail "a maintainer script does not parse"
depends=$(dpkg-deb -f "$rt" Depends)
echo "package_test: Depends: $depends"
for d in libddsc0debian libyaml-cpp libfcl openssl libc6; do
  [[ $depends == *"$d"* ]] || fail "Depends lacks $d: $depends"
done
[[ $(dpkg-deb -f "$dev" Depends) == *cyclonedds-dev* ]] || fail "hexnav-dev does not depend on cyclonedds-dev"

# 3. Unpacked into a staging root: the binaries run from there.
root=$work/root
dpkg-deb -x "$rt" "$root"
dpkg-deb -x "$dev" "$root"
out=$work/plan
"$root/usr/bin/hexnav" plan "$root/usr/share/hexnav/scenarios/u-trap-20.yaml" --json "$out.json" >"$work/plan.log" 2>&1 ||
  { cat "$work/plan.log"; fail "staged hexnav plan"; }
grep -q '"cost"' "$out.json" || { head -c 400 "$out.json"; fail "staged hexnav plan wrote no cost to $out.json"; }
for b in hexnav hexnav-mission-planner hexnav-executive hexnav-sim hexnav-bridge hexnav-make-credentials; do
  "$root/usr/bin/$b" --help >"$work/$b.help" 2>&1 || { cat "$work/$b.help"; fail "staged $b --help"; }
  [[ -s $work/$b.help ]] || fail "staged $b --help printed nothing"
done
for u in "$root"/usr/lib/systemd/system/*.service; do
  exe=$(sed -n 's/^ExecStart=\([^ ]*\).*/\1/p' "$u")
  [[ $exe == /usr/bin/* && -x $root$exe ]] || fail "$(basename "$u"): ExecStart $exe is not a packaged binary"
  envf=$(sed -n 's/^EnvironmentFile=//p' "$u")
  [[ -f $root$envf ]] || fail "$(basename "$u"): EnvironmentFile $envf is not packaged"
done
grep -q '^ExecStart=/usr/bin/hexnav-sim /usr/share/hexnav/scenarios/%i.yaml ' "$root/usr/lib/systemd/system/hexnav-sim@.service" ||
  fail "hexnav-sim@.service does not fly the packaged scenario library"
grep -q 'file:///etc/hexnav/cyclonedds.xml' "$root/etc/hexnav/hexnav.env" || fail "hexnav.env does not name /etc/hexnav/cyclonedds.xml"
# Fail closed (docs/security.md#fail-closed): the packaged env does not run plain, and a refusal
# (exit 2: no credentials) is not restarted.
grep -q '^HEXNAV_PLAIN=' "$root/etc/hexnav/hexnav.env" && fail "the packaged hexnav.env runs the services plain"
for u in hexnav-mission-planner.service hexnav-executive.service; do
  grep -q '^RestartPreventExitStatus=2' "$root/usr/lib/systemd/system/$u" || fail "$u restarts a refused start"
done

# install-services.sh --config-only on top of the package: a multi-host cyclonedds.xml replaces
# the package's loopback one; no binary or unit of the build tree is copied.
"$src/deploy/install-services.sh" --root "$root" --config-only --multihost eth1 10.0.0.1 10.0.0.2 planner executive \
  >"$work/config-only.log" 2>&1 || { cat "$work/config-only.log"; fail "install-services.sh --config-only over the package"; }
grep -q 'name="eth1"' "$root/etc/hexnav/cyclonedds.xml" && grep -q 'address="10.0.0.2"' "$root/etc/hexnav/cyclonedds.xml" ||
  fail "--config-only --multihost did not write the multi-host cyclonedds.xml"
[[ ! -e $root/usr/local/bin/hexnav-executive ]] || fail "--config-only copied the build's binaries"

# 4. An external component against the staged install (nothing of the source tree but examples/).
cmake -S "$src/examples/monitor" -B "$work/monitor" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$root/usr" -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON >"$work/monitor.log" 2>&1 ||
  { cat "$work/monitor.log"; fail "examples/monitor does not configure against the staged hexnav-dev"; }
grep -q "$root/usr/lib/.*cmake/hexnav" "$work/monitor/CMakeCache.txt" || fail "examples/monitor found a hexnav other than the staged one"
cmake --build "$work/monitor" >>"$work/monitor.log" 2>&1 || { cat "$work/monitor.log"; fail "examples/monitor does not build"; }
"$work/monitor/hexnav-monitor" --help | grep -q 'mode, position and clearance' || fail "hexnav-monitor --help"
set +e
"$work/monitor/hexnav-monitor" --domain 1 --bogus 2 2>"$work/monitor.err"
st=$?
set -e
((st == 2)) && grep -q -- '--bogus' "$work/monitor.err" || fail "hexnav-monitor: a bad argument gives exit $st, not 2 naming it"
# The monitor watches a lockstep mission flown by the staged package's own binaries: it prints
# the vehicle's mode, position and clearance from hexnav's topics.
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$src/deploy/cyclonedds-loopback.xml}
export HEXNAV_PLAIN=1  # not a security test: plain, asked for (docs/security.md#fail-closed)
"$work/monitor/hexnav-monitor" --domain "$domain" --timeout 60 >"$work/monitor.out" 2>"$work/monitor.err" &
monitor=$!
"$root/usr/bin/hexnav" mission "$root/usr/share/hexnav/scenarios/u-trap-20.yaml" --out "$work/mission" --domain "$domain" \
  >"$work/mission.log" 2>&1 </dev/null || { cat "$work/mission.log"; kill "$monitor" 2>/dev/null; fail "staged hexnav mission"; }
grep -q 'reached the goal' "$work/mission.log" || { cat "$work/mission.log"; kill "$monitor" 2>/dev/null; fail "staged mission did not reach the goal"; }
# The monitor ends on the ARRIVED status (or, had it missed it, 60 s after the last status).
set +e
wait "$monitor"
st=$?
set -e
monitor=
cat "$work/monitor.out"
grep -qE '^t +[0-9.]+ s  mode [a-z]+ +position \( *-?[0-9.]+, *-?[0-9.]+\) m  clearance +[0-9.]+ m$' "$work/monitor.out" ||
  { cat "$work/monitor.err"; fail "hexnav-monitor printed no mode/position/clearance line"; }
((st == 0)) && tail -n1 "$work/monitor.out" | grep -q 'mode arrived' ||
  { cat "$work/monitor.err"; fail "hexnav-monitor did not end on the mission's ARRIVED status (exit $st)"; }
echo "package_test: OK"
