#!/usr/bin/env bash
# deploy/security/make-credentials.sh (docs/security.md#the-files): keys and directories not
# readable by others, expiry stated, every document signed and verifying against the CA, each
# role allowed exactly its table's topics, and a second run changing nothing (idempotent).
#
#   tests/security/credentials_test.sh SOURCE_DIR
set -euo pipefail
src=${1:?usage: credentials_test.sh SOURCE_DIR}
work=$(mktemp -d /tmp/hexnav-cred-test-XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "credentials_test: FAILED: $*"; exit 1; }

out=$work/c
"$src/deploy/security/make-credentials.sh" --out "$out" --roles "executive-1 observer ground-station" > "$work/first.log"
grep -q "executive-1: identity CN=executive-1,O=hexnav, valid until" "$work/first.log" || fail "no expiry stated: $(cat "$work/first.log")"
grep -q "new CA .*valid until" "$work/first.log" || fail "no CA expiry stated"

[[ $(stat -c %a "$out") == 700 && $(stat -c %a "$out/ca") == 700 ]] || fail "credential directories not 0700"
[[ $(stat -c %a "$out/ca/ca_key.pem") == 600 ]] || fail "CA key not 0600"
[[ $(stat -c %a "$out/permissions-ca") == 700 && $(stat -c %a "$out/permissions-ca/permissions_ca_key.pem") == 600 ]] || fail "permissions CA not 0700/0600"
for r in executive-1 observer ground-station; do
  [[ $(stat -c %a "$out/$r") == 700 ]] || fail "$r/ not 0700"
  [[ $(stat -c %a "$out/$r/identity_key.pem") == 600 ]] || fail "$r key not 0600"
  openssl verify -CAfile "$out/$r/identity_ca.pem" "$out/$r/identity.pem" >/dev/null || fail "$r identity does not verify"
  for d in governance permissions; do
    openssl smime -verify -text -in "$out/$r/$d.p7s" -CAfile "$out/$r/permissions_ca.pem" >/dev/null 2>&1 || fail "$r $d.p7s does not verify"
  done
done

# The table: the executive reads flight_command and writes velocity_command; the ground station
# writes flight_command; the observer writes nothing and reads no command topic.
perm() { sed -n "/<$2>/,/<\/$2>/p" "$out/$1/permissions.xml"; }
perm executive-1 publish | grep -q "hexnav/velocity_command" || fail "executive-1 may not publish velocity_command"
perm executive-1 subscribe | grep -q "hexnav/flight_command" || fail "executive-1 may not read flight_command"
# Who speaks for whom: executive-1 publishes velocity_command and executive_status in its own
# partition v1 only (the rule naming each topic names v1); the observer reads the status in any.
rule_of() {  # rule_of ROLE KIND TOPIC: the role's KIND rules naming TOPIC, one a line
  awk -v k="$2" -v t="<topic>$3</topic>" '$0 ~ "<" k ">" { r = "" } { r = r $0 } $0 ~ "</" k ">" { if (index(r, t)) print r }' \
    "$out/$1/permissions.xml"
}
for t in hexnav/velocity_command hexnav/executive_status; do
  [[ $(rule_of executive-1 publish "$t") == *"<partitions><partition>v1</partition></partitions>"* &&
     $(rule_of executive-1 publish "$t" | wc -l) == 1 ]] ||
    fail "executive-1's $t is not limited to partition v1: $(rule_of executive-1 publish "$t")"
done
[[ $(rule_of observer subscribe hexnav/executive_status) == *"<partition>*</partition>"* ]] ||
  fail "the observer does not read executive_status in every partition: $(rule_of observer subscribe hexnav/executive_status)"
perm ground-station publish | grep -q "hexnav/flight_command" || fail "ground-station may not publish flight_command"
[[ -z $(perm observer publish) ]] || fail "the observer may publish: $(perm observer publish)"
perm observer subscribe | grep -qE "velocity_command|flight_command|mission_request|replan_request" && fail "the observer may read a command topic"
perm observer subscribe | grep -q "hexnav/executive_status" || fail "the observer may not read executive_status"

# Idempotent: a second run keeps every file as it is but the CRL, renewed on every run.
before=$(cd "$out" && find . -type f ! -name '*.old' ! -name crl.pem ! -name 'crlnumber*' -print0 | sort -z | xargs -0 sha256sum)
"$src/deploy/security/make-credentials.sh" --out "$out" --roles "executive-1 observer ground-station" --quiet
after=$(cd "$out" && find . -type f ! -name '*.old' ! -name crl.pem ! -name 'crlnumber*' -print0 | sort -z | xargs -0 sha256sum)
[[ $before == "$after" ]] || fail "a second run changed: $(diff <(echo "$before") <(echo "$after") | head -5)"
echo "credentials_test: OK: modes, expiry, signatures, the permissions table, idempotent"
