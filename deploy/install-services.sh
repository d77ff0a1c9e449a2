#!/usr/bin/env bash
# Installs hexnav's services on this host from a build (docs/deploy.md):
#   deploy/install-services.sh [--build DIR] [--root DIR] [--multihost IFACE PEER...]
#                              [--security CRED_DIR [--vehicle-id N] | --plain] [--config-only] ROLE...
# ROLE: planner | executive | sim (any of them; a single-host system takes all three).
# Copies the binaries to ROOT/usr/local/bin, the unit files to ROOT/etc/systemd/system, the
# settings to ROOT/etc/hexnav (hexnav.env, cyclonedds.xml: the loopback config, or the multi-host
# template filled in with IFACE and the PEER addresses), the scenario library to
# ROOT/etc/hexnav/scenarios, and creates the `hexnav` user. With --root (staging, packaging,
# tests) it only copies files: no user, no systemctl. Existing /etc/hexnav files are kept.
# --security: CRED_DIR is deploy/security/make-credentials.sh's output; each ROLE's credentials
# (planner: mission-planner, executive: executive-N, sim: sim-N; N from --vehicle-id, default 1)
# go to /etc/hexnav/security/<role> (mode 0700, files 0600, owned by the hexnav user) and a
# drop-in <unit>.d/security.conf sets HEXNAV_SECURITY_DIR for the unit (docs/security.md).
# --plain: the drop-in sets HEXNAV_PLAIN=1 instead (no DDS Security). With neither the units are
# installed but refuse to start (exit 2, not restarted) until credentials are installed: they
# fail closed (docs/security.md#fail-closed).
# --config-only: the Debian package (docs/deploy.md#the-debian-package) already installed the
# binaries, units, settings and scenarios; write only this host's /etc/hexnav/cyclonedds.xml
# (--multihost: replaces the package's loopback one), the credentials and drop-ins, then enable.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$here/build/release
root=
iface=
peers=()
roles=()
security=
vehicle=1
config_only=0
plain=0
while (($#)); do
  case $1 in
    --build) build=${2:?--build needs a directory}; shift 2 ;;
    --root) root=${2:?--root needs a directory}; shift 2 ;;
    --multihost)
      iface=${2:?--multihost needs IFACE and at least one PEER}; shift 2
      while (($#)) && [[ $1 != -* && $1 != planner && $1 != executive && $1 != sim ]]; do peers+=("$1"); shift; done
      ((${#peers[@]})) || { echo "install-services: --multihost needs at least one PEER address" >&2; exit 2; } ;;
    --security) security=${2:?--security needs the credentials directory}; shift 2 ;;
    --vehicle-id) vehicle=${2:?--vehicle-id needs a number}; shift 2 ;;
    --plain) plain=1; shift ;;
    --config-only) config_only=1; shift ;;
    planner|executive|sim) roles+=("$1"); shift ;;
    -h|--help) sed -n '2,21p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "install-services: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
((${#roles[@]})) || { echo "install-services: name at least one ROLE: planner, executive, sim" >&2; exit 2; }
[[ -n $security && $plain == 1 ]] && { echo "install-services: --security and --plain exclude each other" >&2; exit 2; }
if [[ -z $root && $EUID -ne 0 ]]; then echo "install-services: needs root (or --root DIR to stage)" >&2; exit 1; fi

declare -A exe=([planner]=hexnav-mission-planner [executive]=hexnav-executive [sim]=hexnav-sim)
declare -A unit=([planner]=hexnav-mission-planner.service [executive]=hexnav-executive.service [sim]=hexnav-sim@.service)
if ((config_only)); then
  for r in "${roles[@]}"; do
    [[ -e $root/usr/lib/systemd/system/${unit[$r]} || -e $root/lib/systemd/system/${unit[$r]} ]] ||
      { echo "install-services: --config-only: ${unit[$r]} is not installed: install the hexnav package first (docs/deploy.md)" >&2; exit 1; }
  done
  # The package's cyclonedds.xml is the loopback one: a multi-host config replaces it.
  [[ -n $iface ]] && rm -f "$root/etc/hexnav/cyclonedds.xml"
else
  for r in "${roles[@]}"; do
    [[ -x $build/bin/${exe[$r]} ]] || { echo "install-services: $build/bin/${exe[$r]} is missing: build first (cmake --build --preset release)" >&2; exit 1; }
  done

  install -d "$root/usr/local/bin" "$root/etc/systemd/system" "$root/etc/hexnav/scenarios"
  for r in "${roles[@]}"; do
    install -m 0755 "$build/bin/${exe[$r]}" "$root/usr/local/bin/"
    install -m 0644 "$here/deploy/systemd/${unit[$r]}" "$root/etc/systemd/system/"
    echo "install-services: $r: /usr/local/bin/${exe[$r]}, /etc/systemd/system/${unit[$r]}"
  done
  install -m 0644 "$here"/sim/scenarios/*.yaml "$root/etc/hexnav/scenarios/"
  [[ -e $root/etc/hexnav/hexnav.env ]] || install -m 0644 "$here/deploy/systemd/hexnav.env" "$root/etc/hexnav/hexnav.env"
fi
install -d "$root/etc/hexnav"
if [[ ! -e $root/etc/hexnav/cyclonedds.xml ]]; then
  if [[ -n $iface ]]; then
    # One <Peer> per address, in place of the template's placeholders.
    peer_xml=
    for p in "${peers[@]}"; do peer_xml+="        <Peer address=\"$p\"/>\n"; done
    sed -e "s/@IFACE@/$iface/" -e '/@PEER_[0-9]*@/d' "$here/deploy/cyclonedds-multihost.xml" |
      sed -e "s#<Peers>#<Peers>\n${peer_xml%\\n}#" > "$root/etc/hexnav/cyclonedds.xml"
    echo "install-services: /etc/hexnav/cyclonedds.xml: interface $iface, peers ${peers[*]}"
  else
    install -m 0644 "$here/deploy/cyclonedds-loopback.xml" "$root/etc/hexnav/cyclonedds.xml"
    echo "install-services: /etc/hexnav/cyclonedds.xml: loopback (all services on this host)"
  fi
fi

if [[ -n $security ]]; then
  [[ $vehicle =~ ^[0-9]+$ ]] || { echo "install-services: --vehicle-id wants a number, got '$vehicle'" >&2; exit 2; }
  declare -A cred_role=([planner]=mission-planner [executive]=executive-$vehicle [sim]=sim-$vehicle)
  if [[ -z $root ]]; then id hexnav >/dev/null 2>&1 || useradd --system --no-create-home --shell /usr/sbin/nologin hexnav; fi
  install -d -m 0755 "$root/etc/hexnav/security"
  for r in "${roles[@]}"; do
    c=${cred_role[$r]}
    [[ -s $security/$c/identity.pem && -s $security/$c/permissions.p7s ]] ||
      { echo "install-services: $security/$c: no credentials for role $c (deploy/security/make-credentials.sh --out $security --vehicles $vehicle)" >&2; exit 1; }
    dest=$root/etc/hexnav/security/$c
    install -d -m 0700 "$dest"
    for f in identity_ca.pem permissions_ca.pem identity.pem identity_key.pem governance.p7s permissions.p7s crl.pem; do
      [[ -e $security/$c/$f ]] && install -m 0600 "$security/$c/$f" "$dest/$f"
    done
    [[ -z $root ]] && chown -R hexnav:hexnav "$dest"
    install -d "$root/etc/systemd/system/${unit[$r]}.d"
    printf '# DDS Security for this unit (deploy/install-services.sh --security; docs/security.md)\n[Service]\nEnvironment=HEXNAV_SECURITY_DIR=/etc/hexnav/security/%s\n' \
      "$c" > "$root/etc/systemd/system/${unit[$r]}.d/security.conf"
    echo "install-services: $r: credentials of $c in /etc/hexnav/security/$c (0700), ${unit[$r]}.d/security.conf"
  done
fi

if ((plain)); then
  for r in "${roles[@]}"; do
    install -d "$root/etc/systemd/system/${unit[$r]}.d"
    rm -f "$root/etc/systemd/system/${unit[$r]}.d/security.conf"
    printf '# Plain, asked for explicitly (deploy/install-services.sh --plain; docs/security.md#fail-closed)\n[Service]\nEnvironment=HEXNAV_PLAIN=1\n' \
      > "$root/etc/systemd/system/${unit[$r]}.d/plain.conf"
    echo "install-services: $r: plain (no DDS Security), ${unit[$r]}.d/plain.conf"
  done
elif [[ -z $security ]]; then
  for r in "${roles[@]}"; do
    [[ -e $root/etc/systemd/system/${unit[$r]}.d/security.conf || -e $root/etc/systemd/system/${unit[$r]}.d/plain.conf ]] && continue
    echo "install-services: $r: no credentials: ${unit[$r]} refuses to start until they are installed (--security CRED_DIR), or run it plain with --plain" >&2
  done
fi
if [[ -n $security ]]; then
  for r in "${roles[@]}"; do rm -f "$root/etc/systemd/system/${unit[$r]}.d/plain.conf"; done
fi

if [[ -z $root ]]; then
  id hexnav >/dev/null 2>&1 || useradd --system --no-create-home --shell /usr/sbin/nologin hexnav
  if command -v systemctl >/dev/null && [[ -d /run/systemd/system ]]; then
    systemctl daemon-reload
    for r in "${roles[@]}"; do [[ $r == sim ]] || systemctl enable --now "${unit[$r]}"; done
    echo "install-services: enabled and started; logs: journalctl -u hexnav-executive -f"
  else
    echo "install-services: no running systemd here: start the services by hand (docs/deploy.md)"
  fi
fi
