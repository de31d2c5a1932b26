#include "flock/common/dds/security.hpp"

#include <openssl/asn1.h>
#include <openssl/bn.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <memory>

namespace flock::dds {
namespace {

namespace fs = std::filesystem;

template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;
using Crl = std::unique_ptr<X509_CRL, Deleter<X509_CRL, X509_CRL_free>>;

std::string openssl_error() {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  if (e == 0) return "no detail";
  char text[256];
  ERR_error_string_n(e, text, sizeof text);
  return text;
}

std::unexpected<DdsError> fail(const fs::path& file, const std::string& what) {
  return std::unexpected(DdsError{DdsErrc::kSecurity, "security enclave file '" + file.string() + "': " + what});
}

std::expected<Bio, DdsError> open_file(const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return fail(file, "missing (make the enclave with scripts/keystore.sh enclave)");
  Bio bio(BIO_new_file(file.c_str(), "r"));
  if (!bio) return fail(file, "cannot be read (" + openssl_error() + ")");
  return bio;
}

std::expected<Cert, DdsError> read_cert(const fs::path& file) {
  auto bio = open_file(file);
  if (!bio) return std::unexpected(bio.error());
  Cert cert(PEM_read_bio_X509(bio->get(), nullptr, nullptr, nullptr));
  if (!cert) return fail(file, "not a PEM certificate (" + openssl_error() + ")");
  return cert;
}

/// Whether the enclave has a CRL: anything at its path, a dangling link included, which then fails
/// to read instead of quietly turning the revocation check off.
bool has_crl(const fs::path& dir) {
  std::error_code ec;
  return fs::exists(fs::symlink_status(dir / kEnclaveCrlFile, ec));
}

std::expected<Crl, DdsError> read_crl(const fs::path& file) {
  auto bio = open_file(file);
  if (!bio) return std::unexpected(bio.error());
  Crl crl(PEM_read_bio_X509_CRL(bio->get(), nullptr, nullptr, nullptr));
  if (!crl) return fail(file, "not a PEM certificate revocation list (" + openssl_error() + ")");
  return crl;
}

/// The verification errors that are the CRL's, not the certificate's.
bool is_crl_error(int err) {
  switch (err) {
    case X509_V_ERR_UNABLE_TO_GET_CRL:
    case X509_V_ERR_UNABLE_TO_DECRYPT_CRL_SIGNATURE:
    case X509_V_ERR_CRL_SIGNATURE_FAILURE:
    case X509_V_ERR_CRL_NOT_YET_VALID:
    case X509_V_ERR_CRL_HAS_EXPIRED:
    case X509_V_ERR_ERROR_IN_CRL_LAST_UPDATE_FIELD:
    case X509_V_ERR_ERROR_IN_CRL_NEXT_UPDATE_FIELD:
    case X509_V_ERR_UNABLE_TO_GET_CRL_ISSUER:
    case X509_V_ERR_KEYUSAGE_NO_CRL_SIGN:
    case X509_V_ERR_UNHANDLED_CRITICAL_CRL_EXTENSION:
    case X509_V_ERR_DIFFERENT_CRL_SCOPE:
    case X509_V_ERR_CRL_PATH_VALIDATION_ERROR:
      return true;
    default:
      return false;
  }
}

/// "YYYY-MM-DD HH:MM:SS UTC"
std::string utc_text(const ASN1_TIME* time) {
  std::tm tm{};
  if (time == nullptr || ASN1_TIME_to_tm(time, &tm) != 1) return "at an unreadable time";
  char text[32];
  return std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S UTC", &tm) > 0 ? text : "?";
}

/// A certificate's serial number in upper-case hex, as keystore.sh and openssl print it.
std::string serial_text(X509* cert) {
  using Bn = std::unique_ptr<BIGNUM, Deleter<BIGNUM, BN_free>>;
  Bn bn(ASN1_INTEGER_to_BN(X509_get0_serialNumber(cert), nullptr));
  if (!bn) return "?";
  char* hex = BN_bn2hex(bn.get());
  if (hex == nullptr) return "?";
  std::string out(hex);
  OPENSSL_free(hex);
  return out;
}

std::string subject_of(X509* cert) {
  Bio out(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(out.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  BUF_MEM* mem = nullptr;
  BIO_get_mem_ptr(out.get(), &mem);
  return mem == nullptr ? std::string() : std::string(mem->data, mem->length);
}

/// The vehicle of an agent's or the leader's certificate: OU "agent N" or "leader N" (keystore.sh).
std::uint32_t vehicle_of(X509* cert) {
  X509_NAME* name = X509_get_subject_name(cert);
  const int at = X509_NAME_get_index_by_NID(name, NID_organizationalUnitName, -1);
  if (at < 0) return 0;
  const ASN1_STRING* data = X509_NAME_ENTRY_get_data(X509_NAME_get_entry(name, at));
  const std::string_view ou(reinterpret_cast<const char*>(ASN1_STRING_get0_data(data)),
                            static_cast<std::size_t>(ASN1_STRING_length(data)));
  for (std::string_view role : {"agent ", "leader "}) {
    if (!ou.starts_with(role)) continue;
    std::uint32_t id = 0;
    const auto digits = ou.substr(role.size());
    auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), id);
    if (ec == std::errc() && end == digits.data() + digits.size()) return id;
  }
  return 0;
}

/// The signed document must verify as Fast DDS 2.9 verifies it: an S/MIME signature whose signer
/// chains to the permissions CA, for the S/MIME signing purpose (the CA's key usage must include
/// digitalSignature).
std::expected<void, DdsError> verify_signed(const fs::path& file, X509* permissions_ca) {
  auto bio = open_file(file);
  if (!bio) return std::unexpected(bio.error());
  BIO* content = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(bio->get(), &content));
  Bio content_owner(content);
  if (!p7) return fail(file, "not an S/MIME signed document (" + openssl_error() + ")");
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), permissions_ca);
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1) {
    return fail(file, "its signature does not verify against the permissions CA (permissions_ca.cert.pem): " +
                          openssl_error());
  }
  return {};
}

}  // namespace

std::expected<EnclaveInfo, DdsError> check_enclave(const std::string& dir_text) {
  const fs::path dir(dir_text);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    return std::unexpected(DdsError{DdsErrc::kSecurity, "security enclave '" + dir_text +
                                                            "' is not a folder (expected DIR/enclaves/NAME of a "
                                                            "keystore made by scripts/keystore.sh)"});
  }
  auto identity_ca = read_cert(dir / "identity_ca.cert.pem");
  if (!identity_ca) return std::unexpected(identity_ca.error());
  auto cert = read_cert(dir / "cert.pem");
  if (!cert) return std::unexpected(cert.error());
  const fs::path crl_file = dir / kEnclaveCrlFile;
  Crl crl;
  if (has_crl(dir)) {
    auto read = read_crl(crl_file);
    if (!read) return std::unexpected(read.error());
    crl = std::move(*read);
  }

  // With a CRL, verified as Fast DDS 2.9's PKI-DH verifies: the CRL in the store and
  // X509_V_FLAG_CRL_CHECK (the certificate itself, against its issuer's CRL).
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), identity_ca->get());
  if (crl) {
    X509_STORE_add_crl(store.get(), crl.get());
    X509_STORE_set_flags(store.get(), X509_V_FLAG_CRL_CHECK);
  }
  StoreCtx ctx(X509_STORE_CTX_new());
  X509_STORE_CTX_init(ctx.get(), store.get(), cert->get(), nullptr);
  if (X509_verify_cert(ctx.get()) != 1) {
    const int err = X509_STORE_CTX_get_error(ctx.get());
    const char* why = X509_verify_cert_error_string(err);
    if (err == X509_V_ERR_CERT_REVOKED) {
      X509_REVOKED* entry = nullptr;
      const std::string when = X509_CRL_get0_by_cert(crl.get(), &entry, cert->get()) == 1 && entry != nullptr
                                   ? ", revoked " + utc_text(X509_REVOKED_get0_revocationDate(entry))
                                   : std::string();
      return fail(dir / "cert.pem",
                  "certificate revoked: the keystore's revocation list '" + crl_file.string() + "' lists its serial " +
                      serial_text(cert->get()) + when +
                      ": this identity is no longer admitted (every process started with that list refuses it); give "
                      "it a new certificate with scripts/keystore.sh enclave (docs/security.md, \"Revoking and "
                      "re-keying\")");
    }
    if (is_crl_error(err)) {
      return fail(crl_file, std::string(why) +
                                " (it must be the revocation list of this enclave's identity CA, valid now: copy "
                                "public/identity_crl.pem of the keystore)");
    }
    if (err == X509_V_ERR_CERT_HAS_EXPIRED || err == X509_V_ERR_CERT_NOT_YET_VALID)
      return fail(dir / "cert.pem", std::string(why) + " (make a new one with scripts/keystore.sh enclave)");
    return fail(dir / "cert.pem", std::string("not signed by this keystore's identity CA (identity_ca.cert.pem): ") + why);
  }

  auto key_bio = open_file(dir / "key.pem");
  if (!key_bio) return std::unexpected(key_bio.error());
  Key key(PEM_read_bio_PrivateKey(key_bio->get(), nullptr, nullptr, nullptr));
  if (!key) return fail(dir / "key.pem", "not a PEM private key (" + openssl_error() + ")");
  if (X509_check_private_key(cert->get(), key.get()) != 1) {
    ERR_clear_error();
    return fail(dir / "key.pem", "not the key of cert.pem");
  }

  auto permissions_ca = read_cert(dir / "permissions_ca.cert.pem");
  if (!permissions_ca) return std::unexpected(permissions_ca.error());
  for (const char* doc : {"governance.p7s", "permissions.p7s"}) {
    if (auto ok = verify_signed(dir / doc, permissions_ca->get()); !ok) return std::unexpected(ok.error());
  }

  EnclaveInfo info;
  info.subject = subject_of(cert->get());
  info.vehicle_id = vehicle_of(cert->get());
  int days = 0, seconds = 0;
  if (ASN1_TIME_diff(&days, &seconds, nullptr, X509_get0_notAfter(cert->get())) == 1)
    info.valid_for_s = days * 86400.0 + seconds;
  return info;
}

void add_security_properties(eprosima::fastdds::dds::DomainParticipantQos& qos, const std::string& dir_text) {
  const fs::path dir = fs::absolute(dir_text);
  auto uri = [&dir](const char* file) { return "file://" + (dir / file).string(); };
  auto& p = qos.properties().properties();
  p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", uri("identity_ca.cert.pem"));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri("cert.pem"));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", uri("key.pem"));
  if (has_crl(dir)) p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_crl", uri(kEnclaveCrlFile));
  p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", uri("permissions_ca.cert.pem"));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", uri("governance.p7s"));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", uri("permissions.p7s"));
  p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  // Debugging: Fast DDS's own security log (why a handshake or a permission check failed).
  if (const char* file = std::getenv("FLOCK_DDS_SECURITY_LOG"); file != nullptr && *file != '\0') {
    p.emplace_back("dds.sec.log.plugin", "builtin.DDS_LogTopic");
    p.emplace_back("dds.sec.log.builtin.DDS_LogTopic.logging_level", "DEBUG_LEVEL");
    p.emplace_back("dds.sec.log.builtin.DDS_LogTopic.log_file", file);
  }
}

std::string vehicle_partition(std::uint32_t id) { return "@v" + std::to_string(id); }

std::optional<std::uint32_t> parse_vehicle_partition(std::string_view partition) {
  if (!partition.starts_with("@v") || partition.size() < 3) return std::nullopt;
  std::uint32_t id = 0;
  const auto digits = partition.substr(2);
  auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), id);
  if (ec != std::errc() || end != digits.data() + digits.size()) return std::nullopt;
  return id;
}

void WriterOwnership::set(const Handle& writer, const std::vector<std::string>& partitions) {
  Seen seen;
  for (const auto& p : partitions) {
    if (auto id = parse_vehicle_partition(p)) seen.ids.push_back(*id);
    for (const auto& prefix : spatial_prefixes_)
      if (p.starts_with(prefix)) seen.in_spatial = true;
  }
  std::lock_guard lock(mutex_);
  writers_[writer] = std::move(seen);
}

void WriterOwnership::remove(const Handle& writer) {
  std::lock_guard lock(mutex_);
  writers_.erase(writer);
}

bool WriterOwnership::owns(const Handle& writer, std::uint32_t id) const {
  std::lock_guard lock(mutex_);
  auto it = writers_.find(writer);
  return it != writers_.end() && std::ranges::find(it->second.ids, id) != it->second.ids.end();
}

std::optional<bool> WriterOwnership::in_spatial(const Handle& writer) const {
  std::lock_guard lock(mutex_);
  auto it = writers_.find(writer);
  if (it == writers_.end()) return std::nullopt;
  return it->second.in_spatial;
}

}  // namespace flock::dds
