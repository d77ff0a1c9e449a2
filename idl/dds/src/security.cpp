#include "hexnav/dds/security.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <iomanip>
#include <memory>
#include <sstream>
#include <vector>

namespace hexnav::dds {

namespace fs = std::filesystem;

namespace {

template <class T, void (*F)(T*)>
struct Free {
  void operator()(T* p) const { F(p); }
};
using Bio = std::unique_ptr<BIO, Free<BIO, BIO_free_all>>;
using Cert = std::unique_ptr<X509, Free<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Free<EVP_PKEY, EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Free<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Free<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Free<PKCS7, PKCS7_free>>;
using Crl = std::unique_ptr<X509_CRL, Free<X509_CRL, X509_CRL_free>>;

// A credential that does not check: where is the file, what is wrong (security unless given).
Error fault(const fs::path& p, std::string what, ErrorKind kind = ErrorKind::security) { return Error{p.string(), std::move(what), kind}; }

std::string openssl_error() {
  const char* data = nullptr;
  int flags = 0;
  const unsigned long e = ERR_get_error_all(nullptr, nullptr, nullptr, &data, &flags);
  std::string detail = (flags & ERR_TXT_STRING) != 0 && data != nullptr ? std::string(data) : std::string();
  ERR_clear_error();
  if (e == 0) return "no detail from OpenSSL";
  char buf[256];
  ERR_error_string_n(e, buf, sizeof buf);
  // PKCS7_verify's reason ("Verify error: unsuitable certificate purpose") is in the error's data.
  return detail.empty() ? std::string(buf) : std::string(buf) + ": " + detail;
}

std::string asn1_time(const ASN1_TIME* t) {
  Bio b(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(b.get(), t);
  char* data = nullptr;
  const long n = BIO_get_mem_data(b.get(), &data);
  return std::string(data, static_cast<size_t>(n));
}

// The file must exist and be readable; returns it opened.
Result<Bio> open_file(const fs::path& p) {
  std::error_code ec;
  if (!fs::exists(p, ec)) return fault(p, "missing", ErrorKind::not_found);
  Bio b(BIO_new_file(p.c_str(), "r"));
  if (!b) return fault(p, "cannot be read (" + openssl_error() + ")", ErrorKind::io);
  return b;
}

Result<Cert> load_cert(const fs::path& p) {
  Result<Bio> b = open_file(p);
  if (!b) return b.error();
  Cert c(PEM_read_bio_X509(b->get(), nullptr, nullptr, nullptr));
  if (!c) return fault(p, "not a PEM certificate (" + openssl_error() + ")", ErrorKind::parse);
  return c;
}

// A CA certificate: parses, and is valid now.
Result<Cert> load_ca(const fs::path& p) {
  Result<Cert> c = load_cert(p);
  if (!c) return c;
  if (X509_cmp_current_time(X509_get0_notAfter(c->get())) < 0)
    return fault(p, "the CA certificate expired on " + asn1_time(X509_get0_notAfter(c->get())));
  if (X509_cmp_current_time(X509_get0_notBefore(c->get())) > 0)
    return fault(p, "the CA certificate is not valid before " + asn1_time(X509_get0_notBefore(c->get())));
  return c;
}

Store store_of(const Cert& ca, const Crl* crl) {
  Store s(X509_STORE_new());
  X509_STORE_add_cert(s.get(), ca.get());
  if (crl != nullptr) {
    X509_STORE_add_crl(s.get(), crl->get());
    X509_STORE_set_flags(s.get(), X509_V_FLAG_CRL_CHECK);
  }
  return s;
}

std::string subject_of(X509* c) {
  // RFC 2253 order is reversed (most specific first), the one make-credentials.sh writes too.
  Bio b(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(b.get(), X509_get_subject_name(c), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(b.get(), &data);
  return std::string(data, static_cast<size_t>(n));
}

// "CN=a,O=b" and "O=b, CN=a" are the same name: compare the sorted, trimmed parts.
std::vector<std::string> name_parts(const std::string& name) {
  std::vector<std::string> parts;
  std::stringstream in(name);
  std::string part;
  while (std::getline(in, part, ',')) {
    const auto b = part.find_first_not_of(" \t\n");
    const auto e = part.find_last_not_of(" \t\n");
    if (b != std::string::npos) parts.push_back(part.substr(b, e - b + 1));
  }
  std::sort(parts.begin(), parts.end());
  return parts;
}

// Verifies an S/MIME-signed document against the permissions CA; returns its text.
Result<std::string> verified_document(const fs::path& p, const Cert& ca, const fs::path& ca_path, const char* what) {
  Result<Bio> in = open_file(p);
  if (!in) return in.error();
  BIO* content = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(in->get(), &content));
  Bio content_owner(content);
  if (!p7) return fault(p, "not an S/MIME signed " + std::string(what) + " (" + openssl_error() + ")", ErrorKind::parse);
  Store store = store_of(ca, nullptr);
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1)
    return fault(p, "bad S/MIME signature: the " + std::string(what) + " was changed after signing or is not signed by the permissions CA " +
                        ca_path.string() + " (" + openssl_error() + ")");
  // Cyclone 0.10.2 takes any signer chaining to the permissions CA (an identity of the same CA
  // could sign itself new permissions); hexnav takes only the permissions CA itself.
  STACK_OF(X509)* signers = PKCS7_get0_signers(p7.get(), nullptr, 0);
  const bool by_ca = signers != nullptr && sk_X509_num(signers) == 1 && X509_cmp(sk_X509_value(signers, 0), ca.get()) == 0;
  std::string signer = signers != nullptr && sk_X509_num(signers) > 0 ? subject_of(sk_X509_value(signers, 0)) : std::string("nobody");
  sk_X509_free(signers);
  if (!by_ca)
    return fault(p, "the " + std::string(what) + " is signed by " + signer + ", not by the permissions CA " + ca_path.string() +
                        " itself (only the permissions CA may sign it)");
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<size_t>(n));
}

std::string element(const std::string& doc, const std::string& name) {
  const std::string open = "<" + name + ">", close = "</" + name + ">";
  const auto b = doc.find(open);
  if (b == std::string::npos) return {};
  const auto e = doc.find(close, b);
  if (e == std::string::npos) return {};
  return doc.substr(b + open.size(), e - b - open.size());
}

// "2027-12-18T18:03:11" (UTC) -> seconds since the epoch; -1 when not that form.
long long iso_utc(const std::string& s) {
  std::tm tm{};
  std::istringstream in(s);
  in >> std::get_time(&tm, "%Y-%m-%dT%H:%M:%S");
  if (in.fail()) return -1;
  return static_cast<long long>(timegm(&tm));
}

std::string mode_of(const struct stat& st) {
  char mode[8];
  std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
  return mode;
}

Result<Credentials> check(const fs::path& dir_in) {
  std::error_code ec;
  if (!fs::is_directory(dir_in, ec)) return fault(dir_in, "missing (not a directory of credentials)", ErrorKind::not_found);
  const fs::path dir = fs::absolute(dir_in, ec);
  if (ec) return fault(dir_in, "cannot be made an absolute path (" + ec.message() + ")", ErrorKind::io);
  {
    // The key's directory: others must not be able to list it, nor swap a file in it.
    struct stat dst {};
    if (::stat(dir.c_str(), &dst) == 0 && (dst.st_mode & 0077) != 0)
      return fault(dir, "the credentials directory is open to group or others (mode " + mode_of(dst) + "; chmod 700 it)");
  }
  Credentials c;
  c.dir = dir;
  c.identity_ca = dir / "identity_ca.pem";
  c.identity = dir / "identity.pem";
  c.private_key = dir / "identity_key.pem";
  c.permissions_ca = dir / "permissions_ca.pem";
  c.governance = dir / "governance.p7s";
  c.permissions = dir / "permissions.p7s";

  const Result<Cert> ca_read = load_ca(c.identity_ca);
  if (!ca_read) return ca_read.error();
  const Cert& ca = *ca_read;
  Crl crl;
  if (fs::exists(dir / "crl.pem", ec)) {
    c.crl = dir / "crl.pem";
    Result<Bio> b = open_file(*c.crl);
    if (!b) return b.error();
    crl.reset(PEM_read_bio_X509_CRL(b->get(), nullptr, nullptr, nullptr));
    if (!crl) return fault(*c.crl, "not a PEM certificate revocation list (" + openssl_error() + ")", ErrorKind::parse);
    const ASN1_TIME* next = X509_CRL_get0_nextUpdate(crl.get());
    if (next != nullptr && X509_cmp_current_time(next) < 0)
      return fault(*c.crl, "the certificate revocation list expired on " + asn1_time(next) +
                               " (renew it: run make-credentials.sh again and install the new crl.pem)");
  }
  const Result<Cert> id_read = load_cert(c.identity);
  if (!id_read) return id_read.error();
  const Cert& id = *id_read;
  const Store store = store_of(ca, crl ? &crl : nullptr);
  StoreCtx ctx(X509_STORE_CTX_new());
  X509_STORE_CTX_init(ctx.get(), store.get(), id.get(), nullptr);
  if (X509_verify_cert(ctx.get()) != 1) {
    const int err = X509_STORE_CTX_get_error(ctx.get());
    const std::string why = X509_verify_cert_error_string(err);
    if (err == X509_V_ERR_CERT_HAS_EXPIRED)
      return fault(c.identity, "the identity certificate expired on " + asn1_time(X509_get0_notAfter(id.get())));
    if (err == X509_V_ERR_CERT_NOT_YET_VALID)
      return fault(c.identity, "the identity certificate is not valid before " + asn1_time(X509_get0_notBefore(id.get())));
    if (err == X509_V_ERR_CRL_HAS_EXPIRED || err == X509_V_ERR_CRL_NOT_YET_VALID)
      return fault(*c.crl, "the certificate revocation list is not valid now (" + why + ")");
    if (err == X509_V_ERR_CERT_REVOKED) return fault(c.identity, "the identity certificate is revoked (" + c.crl->string() + ")");
    if (err == X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT_LOCALLY || err == X509_V_ERR_CERT_SIGNATURE_FAILURE ||
        err == X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT)
      return fault(c.identity, "wrong CA: the identity certificate is not signed by the identity CA " + c.identity_ca.string() + " (" + why + ")");
    return fault(c.identity, "does not verify against " + c.identity_ca.string() + " (" + why + ")");
  }
  c.subject = subject_of(id.get());
  c.not_after = asn1_time(X509_get0_notAfter(id.get()));

  struct stat st {};
  if (::stat(c.private_key.c_str(), &st) != 0) return fault(c.private_key, "missing", ErrorKind::not_found);
  if ((st.st_mode & 0077) != 0)
    return fault(c.private_key, "the private key is readable by others (mode " + mode_of(st) + "; chmod 600 it)");
  {
    Result<Bio> b = open_file(c.private_key);
    if (!b) return b.error();
    Key key(PEM_read_bio_PrivateKey(b->get(), nullptr, nullptr, nullptr));
    if (!key) return fault(c.private_key, "not a PEM private key (" + openssl_error() + ")", ErrorKind::parse);
    if (X509_check_private_key(id.get(), key.get()) != 1) {
      ERR_clear_error();
      return fault(c.private_key, "not the key of the identity certificate " + c.identity.string());
    }
  }

  const Result<Cert> pca = load_ca(c.permissions_ca);
  if (!pca) return pca.error();
  const Result<std::string> governance_read = verified_document(c.governance, *pca, c.permissions_ca, "governance");
  if (!governance_read) return governance_read.error();
  const std::string& governance = *governance_read;
  if (governance.find("<domain_access_rules>") == std::string::npos)
    return fault(c.governance, "signed, but not a governance document (no <domain_access_rules>)", ErrorKind::parse);
  if (governance.find("<rtps_protection_kind>NONE</rtps_protection_kind>") != std::string::npos) {
    const char* allow = std::getenv(kAllowRtpsNoneEnv);
    if (allow == nullptr || std::string(allow) != "1")
      return fault(c.governance, "rtps_protection_kind NONE: the 10 Hz streams (vehicle_state, velocity_command, sim_clock) "
                                 "would travel in clear and unauthenticated; refused (make the credentials with HEXNAV_RTPS_PROTECTION ENCRYPT or SIGN)");
  }
  const Result<std::string> permissions_read = verified_document(c.permissions, *pca, c.permissions_ca, "permissions");
  if (!permissions_read) return permissions_read.error();
  const std::string& permissions = *permissions_read;
  const std::string subject = element(permissions, "subject_name");
  if (subject.empty()) return fault(c.permissions, "signed, but not a permissions document (no <subject_name>)", ErrorKind::parse);
  if (name_parts(subject) != name_parts(c.subject))
    return fault(c.permissions, "the permissions are for " + subject + ", the identity " + c.identity.string() + " is " + c.subject);
  const long long not_after = iso_utc(element(permissions, "not_after"));
  const long long not_before = iso_utc(element(permissions, "not_before"));
  const long long now = static_cast<long long>(std::time(nullptr));
  if (not_after < 0 || not_before < 0)
    return fault(c.permissions, "<validity> has no readable not_before/not_after (YYYY-MM-DDTHH:MM:SS)", ErrorKind::parse);
  if (now > not_after) return fault(c.permissions, "the permissions expired on " + element(permissions, "not_after") + " UTC");
  if (now < not_before) return fault(c.permissions, "the permissions are not valid before " + element(permissions, "not_before") + " UTC");
  return c;
}

std::optional<Credentials>& process_credentials() {
  static std::optional<Credentials> c;
  return c;
}

}  // namespace

Result<Credentials> check_credentials(const fs::path& dir) { return check(dir); }

void use_credentials(std::optional<Credentials> c) { process_credentials() = std::move(c); }
const std::optional<Credentials>& credentials_in_use() { return process_credentials(); }

std::string security_dir(const std::string& flag_value) {
  if (!flag_value.empty()) return flag_value;
  const char* env = std::getenv(kSecurityEnv);
  return env != nullptr ? std::string(env) : std::string();
}

bool plain_requested(bool plain_flag) {
  if (plain_flag) return true;
  const char* env = std::getenv(kPlainEnv);
  return env != nullptr && std::string(env) == "1";
}

Result<std::string> setup_security(const std::string& flag_value, bool plain_flag, const std::vector<std::string>& roles) {
  if (plain_flag && !flag_value.empty()) return Error{"security", "--plain and --security exclude each other"};
  // The flag, then --plain, then the environment: an explicit --plain runs plain even in a unit
  // whose drop-in sets HEXNAV_SECURITY_DIR.
  const std::string dir = plain_flag ? std::string() : security_dir(flag_value);
  if (dir.empty()) {
    if (!plain_requested(plain_flag))
      return Error{"security", std::string("no credentials and plain not asked for: give --security DIR or set ") + kSecurityEnv +
                                   " (a role directory of make-credentials.sh, docs/security.md), or run without DDS Security explicitly with --plain or " +
                                   kPlainEnv + "=1",
                   ErrorKind::security};
    use_credentials(std::nullopt);
    return plain_flag ? std::string("plain: no DDS Security (--plain)") : std::string("plain: no DDS Security (") + kPlainEnv + "=1)";
  }
  Result<Credentials> r = check_credentials(dir);
  if (!r) return Error{"security", "cannot load the credentials: " + r.error().to_string(), r.error().kind};
  if (!roles.empty()) {
    std::string cn;
    for (const std::string& part : name_parts(r->subject))
      if (part.rfind("CN=", 0) == 0) cn = part.substr(3);
    const auto fits = [&](const std::string& x) { return x == cn || (!x.empty() && x.back() == '*' && cn.rfind(x.substr(0, x.size() - 1), 0) == 0); };
    if (std::none_of(roles.begin(), roles.end(), fits)) {
      std::string want;
      for (const std::string& x : roles) want += (want.empty() ? "" : " or ") + x;
      return Error{"security", r->identity.string() + ": the credentials are of role '" + cn + "', this service runs as " + want,
                   ErrorKind::security};
    }
  }
  std::string banner = "secured: DDS Security as " + r->subject + " from " + r->dir.string() + " (identity valid until " + r->not_after + ")";
  use_credentials(std::move(*r));
  return banner;
}

bool is_security_refusal(const std::exception& e) {
  return std::string(e.what()).find("Not Allowed By Security") != std::string::npos;
}

std::string security_refusal(const std::exception& e) {
  const std::optional<Credentials>& c = credentials_in_use();
  return "security: refused by the permissions of " + (c ? c->subject + " (" + c->permissions.string() + ")" : std::string("this role")) +
         ": " + e.what();
}

}  // namespace hexnav::dds
