#!/usr/bin/env bash
# The credential attacks of docs/security.md#what-these-tests-cover, without a DDS domain:
#   - forged permissions: the observer's permissions.xml with every topic added, re-signed with
#     the observer's own identity key, refused by hexnav's start-up check (and by openssl, as
#     Cyclone verifies: no identity chains to the permissions CA, and clientAuth is not S/MIME);
#     on a directory of the one-CA layout (before the permissions CA) the check refuses it too:
#     only the permissions CA itself may sign;
#   - migration: a one-CA directory is migrated by a run of make-credentials.sh, which says what
#     it re-issued and re-signed;
#   - revocation that lasts: every run renews the CRL, the vehicle list is remembered, --revoke
#     reaches every role directory, an expired CRL is named as such by the services' check;
#   - fail closed on modes: a credentials directory open to others is refused, naming it and
#     its mode; HEXNAV_RTPS_PROTECTION=NONE is refused.
#
#   tests/security/attacks_test.sh SOURCE_DIR BIN_DIR
set -euo pipefail
src=${1:?usage: attacks_test.sh SOURCE_DIR BIN_DIR}
bin=${2:?usage: attacks_test.sh SOURCE_DIR BIN_DIR}
work=$(mktemp -d /tmp/hexnav-attacks-test-XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "attacks_test: FAILED: $*"; exit 1; }
mk=$src/deploy/security/make-credentials.sh
export CYCLONEDDS_URI=file://$src/deploy/cyclonedds-loopback.xml

# check DIR: the services' start-up check of a role directory (`hexnav credentials`, the same
# check hexnav-executive and the others run before any participant exists); prints its output,
# returns its exit status.
check() {
  local st=0
  timeout 60 "$bin/hexnav" credentials "$1" > "$work/check.log" 2>&1 || st=$?
  cat "$work/check.log"
  return $st
}
refused() {  # refused DIR TEXT: the check exits 2 and says TEXT
  local st=0 log
  log=$(check "$1") || st=$?
  [[ $st == 2 ]] || fail "$1: exit status $st, not 2: $log"
  [[ $log == *"$2"* ]] || fail "$1: refused, but without '$2': $log"
}

out=$work/c
"$mk" --out "$out" --vehicles "1 2" --quiet
# Two CAs; identities for clients only.
[[ -s $out/permissions-ca/permissions_ca.pem ]] || fail "no permissions CA"
cmp -s "$out/observer/identity_ca.pem" "$out/observer/permissions_ca.pem" && fail "identity CA and permissions CA are one certificate"
openssl x509 -in "$out/observer/identity.pem" -noout -ext extendedKeyUsage | grep -q "TLS Web Client Authentication" ||
  fail "the identity has no extendedKeyUsage clientAuth"
openssl verify -CAfile "$out/observer/permissions_ca.pem" "$out/observer/identity.pem" >/dev/null 2>&1 &&
  fail "an identity chains to the permissions CA"

# ---- Forged permissions --------------------------------------------------------------------
forge() {  # forge DIR: every topic added to its permissions, signed with its own identity
  sed -i 's#<subscribe><topics>#<subscribe><topics><topic>*</topic>#; s#</allow_rule>#<publish><topics><topic>*</topic></topics></publish></allow_rule>#' "$1/permissions.xml"
  openssl smime -sign -in "$1/permissions.xml" -text -out "$1/permissions.p7s" -signer "$1/identity.pem" -inkey "$1/identity_key.pem"
}
cp -a "$out/observer" "$work/forged"
forge "$work/forged"
refused "$work/forged" "$work/forged/permissions.p7s: bad S/MIME signature"
# As Cyclone verifies it (PKCS7_verify against its permissions CA): refused; and against the
# identity CA (the layout of Cyclone issue #1546) the purpose refuses it.
openssl smime -verify -text -in "$work/forged/permissions.p7s" -CAfile "$out/observer/permissions_ca.pem" >/dev/null 2>&1 &&
  fail "openssl verifies the forged permissions against the permissions CA"
why=$(openssl smime -verify -text -in "$work/forged/permissions.p7s" -CAfile "$out/observer/identity_ca.pem" 2>&1 >/dev/null || true)
[[ $why == *"unsuitable certificate purpose"* ]] || fail "a clientAuth identity's signature is not refused for its purpose: $why"
check "$out/observer" >/dev/null || fail "the genuine observer directory is refused: $(cat "$work/check.log")"

# The service itself: hexnav-executive given a forged executive-1 refuses, exit 2, naming it.
cp -a "$out/executive-1" "$work/forged-exec"
forge "$work/forged-exec"
st=0
timeout 60 "$bin/hexnav-executive" --domain 199 --lockstep --rt-priority 0 --no-mlock --security "$work/forged-exec" > "$work/exec.log" 2>&1 || st=$?
[[ $st == 2 ]] && grep -q "$work/forged-exec/permissions.p7s: bad S/MIME signature" "$work/exec.log" ||
  fail "hexnav-executive with forged permissions: status $st: $(cat "$work/exec.log")"

# ---- The one-CA layout (before the permissions CA), and its migration ----------------------
legacy=$work/legacy
cp -a "$out" "$legacy"
rm -rf "$legacy/permissions-ca"
openssl smime -sign -in "$legacy/governance.xml" -text -out "$legacy/governance.p7s" -signer "$legacy/ca/ca.pem" -inkey "$legacy/ca/ca_key.pem"
cat > "$work/noeku.cnf" <<EOF
basicConstraints = critical, CA:false
keyUsage = critical, digitalSignature, keyAgreement
EOF
for r in observer executive-1; do
  d=$legacy/$r
  openssl req -new -key "$d/identity_key.pem" -subj "/CN=$r/O=hexnav" -out "$work/$r.csr"
  openssl x509 -req -in "$work/$r.csr" -CA "$legacy/ca/ca.pem" -CAkey "$legacy/ca/ca_key.pem" -set_serial "0x$(openssl rand -hex 8)" \
    -days 30 -extfile "$work/noeku.cnf" -out "$d/identity.pem" 2>/dev/null
  cp "$legacy/ca/ca.pem" "$d/permissions_ca.pem"
  # and executive_status as it was then: not per vehicle (in the rule of the default partition,
  # beside its ROS 2 mirror), as both roles' documents had it
  sed -i '/<topic>hexnav\/executive_status<\/topic>/d; s#^\( *\)<topic>rt/hexnav/executive_status</topic>#&\n\1<topic>hexnav/executive_status</topic>#' "$d/permissions.xml"
  openssl smime -sign -in "$d/permissions.xml" -text -out "$d/permissions.p7s" -signer "$legacy/ca/ca.pem" -inkey "$legacy/ca/ca_key.pem"
  openssl smime -sign -in "$legacy/governance.xml" -text -out "$d/governance.p7s" -signer "$legacy/ca/ca.pem" -inkey "$legacy/ca/ca_key.pem"
done
check "$legacy/observer" >/dev/null || fail "the one-CA observer is refused before the attack: $(cat "$work/check.log")"
cp -a "$legacy/observer" "$work/forged-legacy"
forge "$work/forged-legacy"
# It verifies against the one CA (what Cyclone 0.10.2 accepts), but hexnav takes only the CA itself.
openssl smime -verify -text -in "$work/forged-legacy/permissions.p7s" -CAfile "$legacy/observer/permissions_ca.pem" >/dev/null 2>&1 ||
  fail "the one-CA forgery does not even verify: the test is not the attack"
refused "$work/forged-legacy" "permissions.p7s: the permissions is signed by O=hexnav,CN=observer, not by the permissions CA"
# The migration says what it did.
"$mk" --out "$legacy" > "$work/migrate.log"
for line in "new permissions CA" "observer: re-issued its identity: no extendedKeyUsage clientAuth" \
            "observer/permissions.p7s: re-signed by the permissions CA" "make-credentials: governance.p7s: re-signed by the permissions CA" \
            "executive-1/permissions.xml: re-issued and re-signed by the permissions CA: executive_status is per vehicle now" \
            "observer/permissions.xml: re-issued and re-signed by the permissions CA: executive_status is per vehicle now"; do
  grep -q "$line" "$work/migrate.log" || fail "the migration did not say '$line': $(cat "$work/migrate.log")"
done
# executive_status per vehicle after the migration: executive-1 publishes it in v1 only, the
# observer reads it in every partition (a rule with the topic names its partition)
rule_of() {  # rule_of FILE KIND: the KIND rules naming hexnav/executive_status, one a line
  awk -v k="$2" '$0 ~ "<" k ">" { r = "" } { r = r $0 } $0 ~ "</" k ">" { if (r ~ /<topic>hexnav\/executive_status</) print r }' "$1"
}
[[ $(rule_of "$legacy/executive-1/permissions.xml" publish) == *"<partition>v1</partition>"* ]] ||
  fail "the migrated executive-1 may publish executive_status outside v1: $(rule_of "$legacy/executive-1/permissions.xml" publish)"
[[ $(rule_of "$legacy/observer/permissions.xml" subscribe) == *"<partition>*</partition>"* ]] ||
  fail "the migrated observer does not read executive_status in every partition: $(rule_of "$legacy/observer/permissions.xml" subscribe)"
[[ $(rule_of "$out/executive-2/permissions.xml" publish) == *"<partition>v2</partition>"* ]] ||
  fail "executive-2 may publish executive_status outside v2"
check "$legacy/executive-1" >/dev/null || fail "the migrated executive-1 is refused: $(cat "$work/check.log")"
check "$legacy/observer" >/dev/null || fail "the migrated observer is refused: $(cat "$work/check.log")"
cp -a "$legacy/observer" "$work/forged-migrated"
forge "$work/forged-migrated"
refused "$work/forged-migrated" "bad S/MIME signature"

# ---- Revocation that lasts ---------------------------------------------------------------------
crlnum() { openssl crl -in "$1" -noout -crlnumber | cut -d= -f2; }
n1=$(crlnum "$out/executive-2/crl.pem")
"$mk" --out "$out" --quiet  # no --vehicles: the list is remembered
[[ $(cat "$out/vehicles") == "1 2" ]] || fail "the vehicle list was not remembered: $(cat "$out/vehicles")"
n2=$(crlnum "$out/executive-2/crl.pem")
[[ $n1 != "$n2" ]] || fail "a run did not renew the CRL (crlNumber $n1)"
serial=$(openssl x509 -in "$out/observer/identity.pem" -noout -serial | cut -d= -f2)
"$mk" --out "$out" --revoke observer --quiet
for d in "$out"/*/; do
  r=$(basename "$d")
  [[ -s $d/identity.pem ]] || continue
  openssl crl -in "$d/crl.pem" -noout -text | grep -q "Serial Number: $serial" || fail "$r/crl.pem does not list the revoked observer"
done
refused "$out/observer" "identity.pem: the identity certificate is revoked"
# An expired CRL is named as such, not as the identity.
"$mk" --out "$out" --crl-end 20200101000000Z --quiet
refused "$out/executive-1" "$out/executive-1/crl.pem: the certificate revocation list expired on Jan  1 00:00:00 2020 GMT"
"$mk" --out "$out" --quiet
check "$out/executive-1" >/dev/null || fail "a renewed CRL is still refused: $(cat "$work/check.log")"

# ---- Modes, RTPS protection --------------------------------------------------------------------
chmod 0755 "$out/executive-1"
refused "$out/executive-1" "$out/executive-1: the credentials directory is open to group or others (mode 0755; chmod 700 it)"
chmod 0700 "$out/executive-1"
chmod 0640 "$out/executive-1/identity_key.pem"
refused "$out/executive-1" "identity_key.pem: the private key is readable by others (mode 0640"
chmod 0600 "$out/executive-1/identity_key.pem"
st=0
HEXNAV_RTPS_PROTECTION=NONE "$mk" --out "$work/none" --roles observer --quiet 2> "$work/none.log" || st=$?
[[ $st == 2 ]] && grep -q "HEXNAV_RTPS_PROTECTION=NONE would leave the 10 Hz streams" "$work/none.log" ||
  fail "HEXNAV_RTPS_PROTECTION=NONE was not refused (status $st): $(cat "$work/none.log")"
echo "attacks_test: OK: forged permissions refused (two CAs, clientAuth, signer is the permissions CA), migration, CRL renewed and reaching every role, expired CRL named, modes"
