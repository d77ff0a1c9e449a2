#pragma once

// DDS Security for hexnav's participants (docs/security.md): one role directory of credentials
// (deploy/security/make-credentials.sh), checked here before any participant exists so that a
// service told to be secure and unable to be says which file is wrong and why, then handed to
// Cyclone's plugins (authentication PKI-DH, access control, AES-GCM-GMAC) as participant QoS
// properties.

#include <filesystem>
#include <optional>
#include <exception>
#include <string>
#include <vector>

#include "hexnav/common/result.hpp"

namespace hexnav::dds {

// The environment variable every service and `hexnav mission` read when --security is not given.
inline constexpr const char* kSecurityEnv = "HEXNAV_SECURITY_DIR";

// One role's files, absolute paths (the names make-credentials.sh writes).
struct Credentials {
  std::filesystem::path dir;
  std::filesystem::path identity_ca, identity, private_key, permissions_ca, governance, permissions;
  std::optional<std::filesystem::path> crl;  // crl.pem when present
  std::string subject;                       // the identity's subject, e.g. "CN=executive-1,O=hexnav"
  std::string not_after;                     // the identity's expiry, e.g. "Dec 18 18:03:11 2027 GMT"
};

// Checks the role directory `dir` with OpenSSL: certificates against the CAs (and the CRL),
// the key against the certificate, governance and permissions against the permissions CA, the
// permissions' subject and validity against the identity. The checked credentials, or an Error
// at the file with the fault (missing: not_found; unreadable: io; not PEM or not the document:
// parse; readable by others, expired, not yet valid, not signed by the CA, revoked, key not the
// certificate's, bad S/MIME signature, permissions for another subject or expired: security).
Result<Credentials> check_credentials(const std::filesystem::path& dir);

// Process-wide: every Participant created after this call authenticates with `c` (nullopt:
// plain participants again). Services call it once in main, before their participants exist.
void use_credentials(std::optional<Credentials> c);
const std::optional<Credentials>& credentials_in_use();

// The environment variable that runs a service or `hexnav mission` plain, as --plain does
// ("1"); anything else, or unset, and they refuse to run without credentials.
inline constexpr const char* kPlainEnv = "HEXNAV_PLAIN";
// The environment variable a benchmark sets ("1") to be allowed a governance with
// rtps_protection_kind NONE (the 10 Hz streams then travel in clear).
inline constexpr const char* kAllowRtpsNoneEnv = "HEXNAV_ALLOW_RTPS_NONE";

// --security's value when given, else $HEXNAV_SECURITY_DIR, else empty.
std::string security_dir(const std::string& flag_value);
// Whether plain was asked for explicitly: the --plain flag, or HEXNAV_PLAIN=1.
bool plain_requested(bool plain_flag);

// For services' main: resolves the directory (flag, then environment), checks it and installs
// it. Fails closed: with neither a directory nor plain asked for explicitly (--plain,
// HEXNAV_PLAIN=1) it refuses. `roles`, when not empty, are the subjects' CNs this program may
// run as (hexnav-executive --vehicle-id 2: "executive-2"; "sim-*": any sim-N); another role's
// credentials are refused. Returns the banner to log ("plain ..." or the role and expiry) when
// the process runs plain or secured as asked, else the Error ("security: ...") to print before
// exiting with status 2.
Result<std::string> setup_security(const std::string& flag_value, bool plain_flag, const std::vector<std::string>& roles = {});

// Whether `e` (a DdsError of creating an entity) is DDS Security refusing it: the role's
// permissions do not allow it. Services then exit 2 with security_refusal()'s reason.
bool is_security_refusal(const std::exception& e);
std::string security_refusal(const std::exception& e);

}  // namespace hexnav::dds
