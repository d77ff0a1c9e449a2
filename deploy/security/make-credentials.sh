#!/usr/bin/env bash
# Makes the DDS Security credentials of a hexnav flight system (docs/security.md):
#   deploy/security/make-credentials.sh [--out DIR] [--vehicles "1 2 ..."] [--days N]
#                                       [--ca-days N] [--domains MIN-MAX] [--roles "R1 R2 ..."] [--quiet]
#   deploy/security/make-credentials.sh --out DIR --role ROLE --start YYYYMMDDHHMMSSZ --end YYYYMMDDHHMMSSZ
#   deploy/security/make-credentials.sh --out DIR --revoke ROLE
# DIR (default ./hexnav-credentials) gets:
#   ca/            the identity CA's key and database: keep it off the vehicles (mode 0700)
#   permissions-ca/ the permissions CA's key: signs governance and permissions, issues no
#                  identity (mode 0700; keep it off the vehicles too)
#   governance.xml the domain's rules (what is encrypted, what is signed, why)
#   vehicles       the vehicle list of the last run (--vehicles when not given)
#   ROLE/          one directory per role, mode 0700, to copy to the host that runs it:
#                  identity_ca.pem permissions_ca.pem identity.pem identity_key.pem (0600)
#                  governance.p7s permissions.xml permissions.p7s crl.pem
# Roles: mission-planner, executive-N, vehicle-N (autopilot and sensors), sim-N (hexnav-sim in
# HIL: vehicle N, its clock and the ground station in one participant), ground-station, observer
# (read-only), ddsperf (benchmarks). Two CAs: the identity CA issues the identities (each with
# extendedKeyUsage clientAuth, so none can sign an S/MIME document), the permissions CA signs
# the governance and every permissions document itself and issues nothing (a role cannot sign
# itself new permissions: docs/security.md#two-cas). Keys are EC P-256. Idempotent: existing CAs
# and identities are kept (an identity is re-issued when missing, expired, not from this CA or
# without clientAuth); documents are signed again only when their text changed or they are not
# signed by the permissions CA itself; the CRL is renewed on every run (--crl-days, 30 by
# default). A directory made before the permissions CA existed is migrated: the run says what
# it re-issued. --role with --start/--end issues that role's identity with the given validity
# (tests: an expired certificate). --revoke ROLE revokes its certificate and writes the CRL
# into every role directory of DIR (docs/security.md#revoke-a-role). --roles makes only the
# roles named (`hexnav mission --secure`'s throw-away credentials). --crl-end YYYYMMDDHHMMSSZ
# writes a CRL whose nextUpdate is that date (tests: an expired CRL).
set -euo pipefail
umask 077

out=hexnav-credentials
vehicles=
days=365
crl_days=30
crl_end=
ca_days=3650
domains="0-230"
quiet=0
only_role=
start=
end=
revoke=
roles=
while (($#)); do
  case $1 in
    --out) out=${2:?--out needs a directory}; shift 2 ;;
    --vehicles) vehicles=${2:?--vehicles needs ids}; shift 2 ;;
    --days) days=${2:?--days needs a number}; shift 2 ;;
    --ca-days) ca_days=${2:?--ca-days needs a number}; shift 2 ;;
    --domains) domains=${2:?--domains needs MIN-MAX}; shift 2 ;;
    --role) only_role=${2:?--role needs a role}; shift 2 ;;
    --start) start=${2:?--start needs a date}; shift 2 ;;
    --end) end=${2:?--end needs a date}; shift 2 ;;
    --revoke) revoke=${2:?--revoke needs a role}; shift 2 ;;
    --roles) roles=${2:?--roles needs role names}; shift 2 ;;
    --crl-days) crl_days=${2:?--crl-days needs a number}; shift 2 ;;
    --crl-end) crl_end=${2:?--crl-end needs a date}; shift 2 ;;
    --quiet) quiet=1; shift ;;
    -h|--help) awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "${BASH_SOURCE[0]}"; exit 0 ;;
    *) echo "make-credentials: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ $domains =~ ^([0-9]+)-([0-9]+)$ ]] || { echo "make-credentials: --domains wants MIN-MAX, got '$domains'" >&2; exit 2; }
dmin=${BASH_REMATCH[1]}
dmax=${BASH_REMATCH[2]}
# The vehicle list: --vehicles, else the last run's (DIR/vehicles), else "1".
if [[ -z $vehicles ]]; then
  if [[ -s $out/vehicles ]]; then vehicles=$(cat "$out/vehicles"); else vehicles="1"; fi
fi
for v in $vehicles; do
  [[ $v =~ ^[0-9]+$ ]] || { echo "make-credentials: vehicle id '$v' is not a number" >&2; exit 2; }
done
command -v openssl >/dev/null || { echo "make-credentials: openssl is not installed" >&2; exit 1; }
say() { ((quiet)) || echo "make-credentials: $*"; }

# ---- The permissions table: docs/dds.md#topics, one line per topic. ------------------------
# topic (without hexnav/) | roles that write it | roles that read it
# Role "executive", "vehicle" and "sim" stand for every executive-N, vehicle-N, sim-N.
# flight_command: the ground station's commands to the executive (fail-safe flight).
TOPICS=(
  "mission_request  | ground-station sim                  | mission-planner executive"
  "global_path      | mission-planner                     | executive sim ground-station observer"
  "replan_request   | executive                           | mission-planner sim ground-station"
  "threat_report    | vehicle sim                         | executive ground-station observer"
  "vehicle_state    | vehicle sim                         | executive ground-station observer"
  "velocity_command | executive                           | vehicle sim"
  "sim_clock        | sim                                 | executive observer"
  "executive_status | executive                           | sim ground-station observer"
  "planner_status   | mission-planner                     | executive sim ground-station observer"
  "flight_command   | ground-station sim                  | executive"
  # --ros2-names (docs/dds.md#ros-2-names): the same data under ROS 2's names, for hexnav's own
  # readers with credentials (a ROS 2 node needs credentials of this CA too: docs/security.md)
  "rt/hexnav/vehicle_state    | vehicle sim           | ground-station observer"
  "rt/hexnav/executive_status | executive             | ground-station observer"
  "rt/hexnav/planner_status   | mission-planner       | ground-station observer"
)
# A topic of the table without a '/' is hexnav/<topic>; with one it is named in full.
full_name() { if [[ $1 == */* ]]; then echo "$1"; else echo "hexnav/$1"; fi; }
# Data protection per topic (governance), with the reason (docs/security.md#governance).
#   ENCRYPT: the mission, its plans, threats, replans, statuses and the ground station's commands:
#            confidential and tamper-proof end to end, on top of RTPS protection.
#   NONE:    the 10 Hz streams (state, command, clock): RTPS protection (ENCRYPT) already encrypts
#            and authenticates every message carrying them; a second pass per sample cost 2.5-3.5
#            us per message and took the secured latency past 1.5x of plain (docs/dds.md).
declare -A PROTECT=(
  [mission_request]=ENCRYPT [global_path]=ENCRYPT [replan_request]=ENCRYPT
  [threat_report]=ENCRYPT [flight_command]=ENCRYPT [executive_status]=ENCRYPT [planner_status]=ENCRYPT
  [vehicle_state]=NONE [velocity_command]=NONE [sim_clock]=NONE
  [rt/hexnav/vehicle_state]=NONE [rt/hexnav/executive_status]=ENCRYPT [rt/hexnav/planner_status]=ENCRYPT
)
# Who speaks for whom (docs/security.md#vehicles-are-separated): the topics whose samples belong
# to one vehicle (prefix v) or one threat source (prefix src), written in partition <prefix><N>.
# executive-N and vehicle-N may publish them only in their own v<N> / src<N>; sim-N (the
# simulator: every simulated vehicle and the threat sources) in any; every reader subscribes
# them in any partition ("*") and the fleet-wide readers check a sample's vehicle_id /
# source_id against its writer's partition. Every other topic stays in the default partition.
declare -A PARTITION_OF=( [vehicle_state]=v [velocity_command]=v [replan_request]=v [executive_status]=v [threat_report]=src )
RTPS_PROTECTION=${HEXNAV_RTPS_PROTECTION:-ENCRYPT}
case $RTPS_PROTECTION in
  ENCRYPT|SIGN) ;;
  NONE) if [[ ${HEXNAV_ALLOW_RTPS_NONE:-} != 1 ]]; then
          echo "make-credentials: HEXNAV_RTPS_PROTECTION=NONE would leave the 10 Hz streams (vehicle_state, velocity_command, sim_clock) in clear and unauthenticated; refused (benchmarks set HEXNAV_ALLOW_RTPS_NONE=1)" >&2
          exit 2
        fi ;;
  *) echo "make-credentials: HEXNAV_RTPS_PROTECTION must be ENCRYPT, SIGN or NONE, got '$RTPS_PROTECTION'" >&2; exit 2 ;;
esac
STREAM_PROTECTION=${HEXNAV_STREAM_PROTECTION:-}
ddsperf_topics="DDSPerf*"

base_roles() {  # the generic role names: executive/vehicle/sim expand per vehicle
  echo "mission-planner ground-station observer ddsperf"
  # The vehicle list: --vehicles, else the last run's (DIR/vehicles), else "1".
if [[ -z $vehicles ]]; then
  if [[ -s $out/vehicles ]]; then vehicles=$(cat "$out/vehicles"); else vehicles="1"; fi
fi
for v in $vehicles; do echo "executive-$v vehicle-$v sim-$v"; done
}
generic() { local r=$1; r=${r%-[0-9]*}; echo "$r"; }  # executive-3 -> executive

mkdir -p "$out"
chmod 0700 "$out"
[[ -n $roles || -n $only_role ]] || { echo "$vehicles" > "$out/vehicles"; chmod 0644 "$out/vehicles"; }
ca=$out/ca
pca=$out/permissions-ca
mkdir -p "$pca"
chmod 0700 "$pca"
mkdir -p "$ca"
chmod 0700 "$ca"

# ---- The CA ---------------------------------------------------------------------------
cat > "$ca/openssl.cnf" <<EOF
[ ca ]
default_ca = hexnav_ca
[ hexnav_ca ]
dir = $ca
database = \$dir/index.txt
serial = \$dir/serial
crlnumber = \$dir/crlnumber
new_certs_dir = \$dir/issued
certificate = \$dir/ca.pem
private_key = \$dir/ca_key.pem
default_md = sha256
default_days = $days
default_crl_days = $crl_days
policy = anything
unique_subject = no
copy_extensions = none
[ anything ]
commonName = supplied
organizationName = optional
organizationalUnitName = optional
[ req ]
distinguished_name = dn
prompt = no
[ dn ]
CN = hexnav
[ v3_ca ]
basicConstraints = critical, CA:true
keyUsage = critical, keyCertSign, cRLSign, digitalSignature
subjectKeyIdentifier = hash
[ v3_permissions_ca ]
basicConstraints = critical, CA:true, pathlen:0
keyUsage = critical, digitalSignature, keyCertSign, cRLSign
subjectKeyIdentifier = hash
[ v3_identity ]
basicConstraints = critical, CA:false
keyUsage = critical, digitalSignature, keyAgreement
extendedKeyUsage = clientAuth
EOF
mkdir -p "$ca/issued"
[[ -e $ca/index.txt ]] || : > "$ca/index.txt"
[[ -e $ca/serial ]] || echo 1000 > "$ca/serial"
[[ -e $ca/crlnumber ]] || echo 1000 > "$ca/crlnumber"

ca_valid() { [[ -s $ca/ca.pem && -s $ca/ca_key.pem ]] && openssl x509 -in "$ca/ca.pem" -noout -checkend 86400 >/dev/null 2>&1; }
if ! ca_valid; then
  openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$ca/ca_key.pem" 2>/dev/null
  chmod 0600 "$ca/ca_key.pem"
  openssl req -new -x509 -config "$ca/openssl.cnf" -extensions v3_ca -key "$ca/ca_key.pem" \
    -subj "/CN=hexnav CA/O=hexnav" -days "$ca_days" -sha256 -out "$ca/ca.pem"
  say "new CA $ca/ca.pem, valid until $(openssl x509 -in "$ca/ca.pem" -noout -enddate | cut -d= -f2)"
fi

# The permissions CA: its own key, self-signed; it signs documents and issues no certificate.
pca_valid() { [[ -s $pca/permissions_ca.pem && -s $pca/permissions_ca_key.pem ]] && openssl x509 -in "$pca/permissions_ca.pem" -noout -checkend 86400 >/dev/null 2>&1; }
if ! pca_valid; then
  openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$pca/permissions_ca_key.pem" 2>/dev/null
  chmod 0600 "$pca/permissions_ca_key.pem"
  openssl req -new -x509 -config "$ca/openssl.cnf" -extensions v3_permissions_ca -key "$pca/permissions_ca_key.pem" \
    -subj "/CN=hexnav permissions CA/O=hexnav" -days "$ca_days" -sha256 -out "$pca/permissions_ca.pem"
  say "new permissions CA $pca/permissions_ca.pem (signs governance and permissions, issues no identity), valid until $(openssl x509 -in "$pca/permissions_ca.pem" -noout -enddate | cut -d= -f2)"
fi

subject_of() { echo "CN=$1,O=hexnav"; }

# issue ROLE [START END]: the role's key (kept when present) and certificate
issue() {
  local role=$1 s=${2:-} e=${3:-} dir=$out/$1
  mkdir -p "$dir"
  chmod 0700 "$dir"
  if [[ ! -s $dir/identity_key.pem ]]; then
    openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$dir/identity_key.pem" 2>/dev/null
  fi
  chmod 0600 "$dir/identity_key.pem"
  local why="new"
  if [[ -s $dir/identity.pem ]]; then
    why="expired or due within a day, or not from this CA"
    openssl x509 -in "$dir/identity.pem" -noout -ext extendedKeyUsage 2>/dev/null | grep -q "TLS Web Client Authentication" ||
      why="no extendedKeyUsage clientAuth (made before the two-CA split)"
  fi
  if [[ -z $s && -s $dir/identity.pem ]] &&
     openssl verify -CAfile "$ca/ca.pem" -purpose sslclient "$dir/identity.pem" >/dev/null 2>&1 &&
     openssl x509 -in "$dir/identity.pem" -noout -ext extendedKeyUsage 2>/dev/null | grep -q "TLS Web Client Authentication" &&
     openssl x509 -in "$dir/identity.pem" -noout -checkend 86400 >/dev/null 2>&1 &&
     [[ $(openssl x509 -in "$dir/identity.pem" -noout -pubkey) == $(openssl pkey -in "$dir/identity_key.pem" -pubout) ]]; then
    return 0
  fi
  openssl req -new -config "$ca/openssl.cnf" -key "$dir/identity_key.pem" -subj "/CN=$role/O=hexnav" \
    -out "$dir/identity.csr"
  local dates=(-days "$days")
  [[ -n $s ]] && dates=(-startdate "$s" -enddate "$e")
  openssl ca -batch -config "$ca/openssl.cnf" -extensions v3_identity -notext "${dates[@]}" \
    -in "$dir/identity.csr" -out "$dir/identity.pem" 2>/dev/null
  rm -f "$dir/identity.csr"
  chmod 0644 "$dir/identity.pem"
  [[ $why == new ]] || say "$role: re-issued its identity: $why"
  say "$role: identity $(subject_of "$role"), valid until $(openssl x509 -in "$dir/identity.pem" -noout -enddate | cut -d= -f2)"
}

# signed_by_pca P7S: the document verifies against the permissions CA and its signer is that CA
signed_by_pca() {
  local p7s=$1
  openssl smime -verify -text -in "$p7s" -CAfile "$pca/permissions_ca.pem" -signer "$p7s.signer" 2>/dev/null | tr -d '\r' > "$p7s.text" &&
    cmp -s <(openssl x509 -in "$p7s.signer" -outform der) <(openssl x509 -in "$pca/permissions_ca.pem" -outform der)
}

# sign_if_changed XML P7S: S/MIME-signs XML with the permissions CA when the signed copy is not
# of this text or not signed by the permissions CA itself
sign_if_changed() {
  local xml=$1 p7s=$2
  # -text wraps the document in a text/plain MIME part with CRLF line ends: compare without them
  if [[ -s $p7s ]] && signed_by_pca "$p7s" && cmp -s "$p7s.text" "$xml"; then
    rm -f "$p7s.text" "$p7s.signer"
    return 0
  fi
  if [[ -s $p7s ]] && ! signed_by_pca "$p7s"; then
    say "${p7s#"$out"/}: re-signed by the permissions CA (it was signed by another key)"
  fi
  rm -f "$p7s.text" "$p7s.signer"
  openssl smime -sign -in "$xml" -text -out "$p7s" -signer "$pca/permissions_ca.pem" -inkey "$pca/permissions_ca_key.pem"
  chmod 0644 "$p7s"
}

iso() { date -u -d "$1" +%Y-%m-%dT%H:%M:%S; }  # openssl's date -> the permissions' format

# ---- Governance -----------------------------------------------------------------------
topic_rule() {  # topic_rule EXPRESSION DATA_PROTECTION
  local why="confidential and tamper-proof end to end"
  [[ $2 == NONE ]] && why="a 10 Hz stream: encrypted and authenticated by RTPS protection ($RTPS_PROTECTION) only"
  [[ $2 == SIGN ]] && why="authenticated per sample, readable on the wire without RTPS protection"
  [[ -n ${3:-} ]] && why=$3
  cat <<EOF
        <!-- $1: $why -->
        <topic_rule>
          <topic_expression>$1</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>NONE</metadata_protection_kind>
          <data_protection_kind>$2</data_protection_kind>
        </topic_rule>
EOF
}
{
  cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- hexnav's domain governance (made by deploy/security/make-credentials.sh; docs/security.md):
     only authenticated participants join; discovery and liveliness are encrypted; every RTPS
     message is protected ($RTPS_PROTECTION); each topic's payload as listed. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>$dmin</min><max>$dmax</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>$RTPS_PROTECTION</rtps_protection_kind>
      <topic_access_rules>
EOF
  for row in "${TOPICS[@]}"; do
    t=$(echo "${row%%|*}" | xargs)
    p=${PROTECT[$t]:?"make-credentials: no protection kind for topic $t"}
    [[ -n $STREAM_PROTECTION && $p == NONE ]] && p=$STREAM_PROTECTION
    topic_rule "$(full_name "$t")" "$p"
  done
  topic_rule "$ddsperf_topics" "${STREAM_PROTECTION:-NONE}" "ddsperf's benchmark topics, protected as the streams are"
  cat <<EOF
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
} > "$out/governance.xml.new"
if cmp -s "$out/governance.xml.new" "$out/governance.xml"; then rm "$out/governance.xml.new"; else mv "$out/governance.xml.new" "$out/governance.xml"; fi
chmod 0644 "$out/governance.xml"
sign_if_changed "$out/governance.xml" "$out/governance.p7s"

# ---- Revocation -----------------------------------------------------------------------
if [[ -n $revoke ]]; then
  [[ -s $out/$revoke/identity.pem ]] || { echo "make-credentials: no identity for role '$revoke' in $out" >&2; exit 2; }
  openssl ca -config "$ca/openssl.cnf" -revoke "$out/$revoke/identity.pem" 2>/dev/null || true
  say "$revoke: revoked"
fi
# Renewed on every run: a CRL past its nextUpdate makes every service refuse to start.
if [[ -n $crl_end ]]; then
  # tests: a CRL that expired (lastUpdate a day before its nextUpdate)
  [[ $crl_end =~ ^([0-9]{4})([0-9]{2})([0-9]{2})([0-9]{2})([0-9]{2})([0-9]{2})Z$ ]] ||
    { echo "make-credentials: --crl-end wants YYYYMMDDHHMMSSZ, got '$crl_end'" >&2; exit 2; }
  crl_end_s=$(date -u -d "${BASH_REMATCH[1]}-${BASH_REMATCH[2]}-${BASH_REMATCH[3]} ${BASH_REMATCH[4]}:${BASH_REMATCH[5]}:${BASH_REMATCH[6]}" +%s)
  crl_start=$(date -u -d "@$((crl_end_s - 86400))" +%Y%m%d%H%M%SZ)
  openssl ca -config "$ca/openssl.cnf" -gencrl -crl_lastupdate "$crl_start" -crl_nextupdate "$crl_end" -out "$ca/crl.pem" 2>/dev/null
else
  openssl ca -config "$ca/openssl.cnf" -gencrl -out "$ca/crl.pem" 2>/dev/null
fi
chmod 0644 "$ca/crl.pem"
say "CRL renewed, next update $(openssl crl -in "$ca/crl.pem" -noout -nextupdate | cut -d= -f2)"

# ---- Identities and permissions -------------------------------------------------------
# topics_of ROLE COLUMN (2 = writes, 3 = reads): the role's topics, one a line
topics_of() {
  local g
  g=$(generic "$1")
  for row in "${TOPICS[@]}"; do
    IFS='|' read -r t w r <<<"$row"
    local col=$w
    [[ $2 == 3 ]] && col=$r
    for x in $col; do
      if [[ $x == "$g" || $x == "$1" ]]; then full_name "$(echo "$t" | xargs)"; break; fi
    done
  done
  if [[ $g == ddsperf ]]; then echo "$ddsperf_topics"; fi
}

permissions() {  # permissions ROLE: the role's permissions document on stdout
  local role=$1 dir=$out/$1 nb na
  nb=$(iso "$(openssl x509 -in "$dir/identity.pem" -noout -startdate | cut -d= -f2)")
  na=$(iso "$(openssl x509 -in "$dir/identity.pem" -noout -enddate | cut -d= -f2)")
  cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- Permissions of hexnav role $role (deploy/security/make-credentials.sh; docs/security.md). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$role">
      <subject_name>$(subject_of "$role")</subject_name>
      <validity><not_before>$nb</not_before><not_after>$na</not_after></validity>
      <allow_rule>
        <domains><id_range><min>$dmin</min><max>$dmax</max></id_range></domains>
EOF
  local w r parts= g n t x
  g=$(generic "$role")
  n=${role##*-}
  # ddsperf puts its ping/pong endpoints in partitions of its own (DDSPerf:...)
  [[ $g == ddsperf ]] && parts="<partitions><partition>*</partition></partitions>"
  w=$(topics_of "$role" 2)
  r=$(topics_of "$role" 3)
  # rule KIND PARTITIONS TOPIC...: one publish or subscribe rule
  rule() {
    local kind=$1 p=$2
    shift 2
    (($#)) || return 0
    echo "        <$kind><topics>"
    for x in "$@"; do echo "          <topic>$x</topic>"; done
    echo "        </topics>$p</$kind>"
  }
  # partitioned TOPIC: the partition prefix of a per-vehicle / per-source topic, else nothing
  partitioned() { local k=${1#hexnav/}; [[ $1 == hexnav/* ]] && echo "${PARTITION_OF[$k]:-}"; }
  local plain_w=() own_v=() own_src=() plain_r=() any_r=()
  for t in $w; do
    case $(partitioned "$t") in
      v) own_v+=("$t") ;;
      src) own_src+=("$t") ;;
      *) plain_w+=("$t") ;;
    esac
  done
  for t in $r; do
    if [[ -n $(partitioned "$t") ]]; then any_r+=("$t"); else plain_r+=("$t"); fi
  done
  rule publish "$parts" "${plain_w[@]}"
  if [[ $g == sim ]]; then
    # the simulator speaks for every vehicle it simulates and every threat source it runs
    rule publish "<partitions><partition>*</partition></partitions>" "${own_v[@]}" "${own_src[@]}"
  else
    rule publish "<partitions><partition>v$n</partition></partitions>" "${own_v[@]}"
    rule publish "<partitions><partition>src$n</partition></partitions>" "${own_src[@]}"
  fi
  rule subscribe "$parts" "${plain_r[@]}"
  rule subscribe "<partitions><partition>*</partition></partitions>" "${any_r[@]}"
  cat <<EOF
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
}

# status_partitioned FILE: "yes" when a rule of the permissions document FILE names
# hexnav/executive_status with a partition (this layout), "no" when only without one (before it)
status_partitioned() {
  awk '/<(publish|subscribe)>/ { rule = "" } { rule = rule $0 }
       /<\/(publish|subscribe)>/ { if (rule ~ /<topic>hexnav\/executive_status</) { seen = 1; if (rule ~ /<partition>/) part = 1 } }
       END { print (seen && !part) ? "no" : "yes" }' "$1"
}

finish_role() {  # the role directory's documents
  local role=$1 dir=$out/$1
  cp "$ca/ca.pem" "$dir/identity_ca.pem.new"
  cp "$pca/permissions_ca.pem" "$dir/permissions_ca.pem.new"
  cp "$out/governance.p7s" "$dir/governance.p7s.new"
  cp "$ca/crl.pem" "$dir/crl.pem.new"
  for f in identity_ca.pem permissions_ca.pem governance.p7s crl.pem; do
    if cmp -s "$dir/$f.new" "$dir/$f"; then rm "$dir/$f.new"; else mv "$dir/$f.new" "$dir/$f"; fi
    chmod 0644 "$dir/$f"
  done
  permissions "$role" > "$dir/permissions.xml.new"
  if cmp -s "$dir/permissions.xml.new" "$dir/permissions.xml"; then
    rm "$dir/permissions.xml.new"
  else
    # an existing document of an older table (a topic added, or partitioned: executive_status in
    # v<N>) is re-issued and re-signed below; say so (a new role's is not news)
    if [[ -s $dir/permissions.xml ]]; then
      local why="its permissions changed"
      if [[ $(status_partitioned "$dir/permissions.xml") == no && $(status_partitioned "$dir/permissions.xml.new") == yes ]]; then
        why="executive_status is per vehicle now (partition v<N>, or any for its readers)"
      fi
      say "$role/permissions.xml: re-issued and re-signed by the permissions CA: $why"
    fi
    mv "$dir/permissions.xml.new" "$dir/permissions.xml"
  fi
  chmod 0644 "$dir/permissions.xml"
  sign_if_changed "$dir/permissions.xml" "$dir/permissions.p7s"
}

if [[ -n $only_role ]]; then
  [[ -z $start || -n $end ]] || { echo "make-credentials: --start needs --end" >&2; exit 2; }
  issue "$only_role" "$start" "$end"
  finish_role "$only_role"
  exit 0
fi
for role in ${roles:-$(base_roles)}; do
  issue "$role"
  finish_role "$role"
done
# Every other role directory of DIR (a vehicle no longer listed, a role made with --roles or
# --role) gets the new CRL and CA certificates too: a revocation reaches all of them.
for d in "$out"/*/; do
  r=$(basename "$d")
  [[ $r == ca || $r == permissions-ca || ! -s $d/identity.pem ]] && continue
  case " ${roles:-$(base_roles | tr '\n' ' ')} " in *" $r "*) continue ;; esac
  finish_role "$r"
done
say "credentials in $out (CA valid until $(openssl x509 -in "$ca/ca.pem" -noout -enddate | cut -d= -f2); identities for $days days)"
