#!/usr/bin/env bash
# Installs the Debian 12 packages hexnav builds and runs with. Idempotent: packages already
# installed are left alone and apt is not touched at all when nothing is missing.
set -euo pipefail

packages=(
  cmake ninja-build g++ pkg-config
  # The sanitizer runtimes of the asan and tsan presets (g++ 12 pulls them in; named here because
  # `deploy/hexnav.sh test` needs them).
  libasan8 libubsan1 liblsan0 libtsan2
  libeigen3-dev catch2 libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libbenchmark-dev libspdlog-dev libfmt-dev
  cyclonedds-dev cyclonedds-tools libfcl-dev libccd-dev
  iproute2
  # WGS84 <-> the map frame (scenario origins, QGroundControl plans, GeoJSON/KML exports).
  libgeographiclib-dev
  # DDS Security (docs/security.md): the plugins ship in libddsc0debian (cyclonedds-dev pulls it
  # in); openssl makes the credentials, libssl-dev lets the services check them before starting.
  openssl libssl-dev
  # The Debian packages (cpack, docs/deploy.md#the-debian-package): dpkg-shlibdeps computes their
  # Depends, file is how CPack finds the ELF files to give it; script(1) for the progress-line test.
  dpkg-dev file bsdutils
  # Another vendor's DDS for the interop tests (tests/interop, docs/dds.md#interoperability):
  # eProsima Fast DDS 2.9 and fastddsgen, which makes its C++ types from idl/ at build time.
  # fastddsgen is Java: where no JRE is installed it pulls openjdk-17-jre-headless (~44 MB download).
  libfastrtps-dev libfastcdr-dev fastddsgen
  # hexnav-bridge (docs/bridge.md): Boost.Beast (header-only, in libboost-dev) serves the Foxglove
  # WebSocket protocol and the page; tests/web drives the page in Debian's headless Chromium and
  # runs its checks on Node (npm installs tests/web's pinned test-only packages).
  libboost-dev chromium nodejs
)
# npm (tests/web, tests/geo: test-only packages pinned by lockfiles): Debian's own package, unless a Node.js that bundles npm (NodeSource's) is installed.
command -v npm >/dev/null || packages+=(npm)


missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo=()
if ((EUID != 0)); then
  command -v sudo >/dev/null || { echo "install-deps: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
  sudo=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -q
"${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
