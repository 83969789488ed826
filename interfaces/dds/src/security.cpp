// DDS Security on a participant (see security.h). Property names and values are those of Fast
// DDS 2.9's built-in plugins (DDS Security 1.1, Sec. 9.3.1 authentication, 9.4.1 access control,
// 9.5 cryptography).
#include "security.h"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <openssl/x509v3.h>

#include <deque>
#include <fastdds/dds/log/Log.hpp>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <utility>
#include <vector>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::dds {

bool SecurityFiles::enabled() const {
  return !identity_ca.empty() || !identity_certificate.empty() || !private_key.empty() ||
         !permissions_ca.empty() || !governance.empty() || !permissions.empty();
}

SecurityFiles TeamSecurityFiles(const std::string& dir, uint32_t robot) {
  const std::string robot_dir = dir + "/robot" + std::to_string(robot);
  SecurityFiles f;
  f.identity_ca = dir + "/ca.pem";
  f.identity_certificate = robot_dir + "/cert.pem";
  f.private_key = robot_dir + "/key.pem";
  f.permissions_ca = dir + "/ca.pem";
  f.governance = dir + "/governance.p7s";
  f.permissions = dir + "/permissions.p7s";
  return f;
}

namespace detail {
namespace {

namespace fdds = eprosima::fastdds::dds;

// The file's text, or IoError naming it and the field that names it.
std::string ReadSecurityFile(const std::string& path, const std::string& field,
                             const std::string& where) {
  if (path.empty()) throw ConfigError(where + " security." + field, "is empty");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot read (security." + field + ")");
  std::ostringstream text;
  text << in.rdbuf();
  if (text.str().empty()) throw IoError(path + ": empty file (security." + field + ")");
  return text.str();
}

void RequireContains(const std::string& text, const std::string& what, const std::string& path,
                     const std::string& field, const std::string& expected) {
  if (text.find(what) == std::string::npos) {
    throw ConfigError(path, "security." + field + " is not " + expected);
  }
}

// Fast DDS reads "file://PATH" (an absolute PATH gives "file:///...").
std::string FileUri(const std::string& path) {
  return "file://" + std::filesystem::absolute(path).lexically_normal().string();
}

// What Fast DDS would refuse without saying which file is wrong, checked with OpenSSL (the
// library its plugins use) so that the error names the file.
std::string SecurityOpenSslError() {
  const unsigned long code = ERR_get_error();
  ERR_clear_error();
  if (code == 0) return "no OpenSSL reason";
  char text[256];
  ERR_error_string_n(code, text, sizeof text);
  return text;
}

struct SecurityBio {
  BIO* bio;
  explicit SecurityBio(const std::string& text)
      : bio(BIO_new_mem_buf(text.data(), static_cast<int>(text.size()))) {}
  ~SecurityBio() { BIO_free(bio); }
};

// The first certificate of a PEM file; ConfigError naming the file otherwise.
std::unique_ptr<X509, decltype(&X509_free)> ReadSecurityCertificate(const std::string& text,
                                                                    const std::string& path,
                                                                    const std::string& field) {
  SecurityBio in(text);
  X509* cert = PEM_read_bio_X509(in.bio, nullptr, nullptr, nullptr);
  if (cert == nullptr) {
    throw ConfigError(path, "security." + field + " is not a readable PEM certificate (" +
                                SecurityOpenSslError() + ")");
  }
  return {cert, &X509_free};
}

// A store that trusts `ca` only, for any purpose (Fast DDS does not ask for one).
std::unique_ptr<X509_STORE, decltype(&X509_STORE_free)> TrustOnly(X509* ca) {
  std::unique_ptr<X509_STORE, decltype(&X509_STORE_free)> store(X509_STORE_new(), &X509_STORE_free);
  X509_STORE_add_cert(store.get(), ca);
  X509_STORE_set_purpose(store.get(), X509_PURPOSE_ANY);
  return store;
}

void CheckIdentity(const SecurityFiles& f, const std::string& ca_text, const std::string& cert_text,
                   const std::string& key_text) {
  auto ca = ReadSecurityCertificate(ca_text, f.identity_ca, "identity_ca");
  auto cert = ReadSecurityCertificate(cert_text, f.identity_certificate, "identity_certificate");
  auto store = TrustOnly(ca.get());
  std::unique_ptr<X509_STORE_CTX, decltype(&X509_STORE_CTX_free)> ctx(X509_STORE_CTX_new(),
                                                                      &X509_STORE_CTX_free);
  X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
  if (X509_verify_cert(ctx.get()) != 1) {
    throw ConfigError(
        f.identity_certificate,
        "security.identity_certificate does not verify against security.identity_ca " +
            f.identity_ca + " (" +
            X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())) + ")");
  }
  SecurityBio key_in(key_text);
  std::unique_ptr<EVP_PKEY, decltype(&EVP_PKEY_free)> key(
      PEM_read_bio_PrivateKey(key_in.bio, nullptr, nullptr, nullptr), &EVP_PKEY_free);
  if (!key) {
    throw ConfigError(f.private_key, "security.private_key is not a readable PEM private key (" +
                                         SecurityOpenSslError() + ")");
  }
  if (X509_check_private_key(cert.get(), key.get()) != 1) {
    ERR_clear_error();
    throw ConfigError(f.private_key,
                      "security.private_key does not belong to "
                      "security.identity_certificate " +
                          f.identity_certificate);
  }
}

// The S/MIME document's signature must verify against the permissions CA.
void CheckSignedDocument(const std::string& text, const std::string& path, const std::string& field,
                         X509* permissions_ca, const std::string& ca_path) {
  SecurityBio in(text);
  BIO* content = nullptr;
  std::unique_ptr<PKCS7, decltype(&PKCS7_free)> p7(SMIME_read_PKCS7(in.bio, &content), &PKCS7_free);
  std::unique_ptr<BIO, decltype(&BIO_free)> content_owner(content, &BIO_free);
  if (!p7) {
    throw ConfigError(path, "security." + field + " is not a readable S/MIME document (" +
                                SecurityOpenSslError() + ")");
  }
  auto store = TrustOnly(permissions_ca);
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, nullptr, PKCS7_TEXT) != 1) {
    throw ConfigError(path, "security." + field +
                                ": the signature does not verify against security.permissions_ca " +
                                ca_path + " (" + SecurityOpenSslError() + ")");
  }
}

// Keeps Fast DDS's error entries (the default stdout consumer stays registered too).
struct ErrorLines {
  std::mutex mutex;
  std::deque<std::pair<size_t, std::string>> lines;  // (index, text), the last kMaxLines
  size_t count = 0;
  static constexpr size_t kMaxLines = 64;
};

ErrorLines& SecurityErrorLines() {
  static ErrorLines lines;
  return lines;
}

class SecurityErrorConsumer : public fdds::LogConsumer {
 public:
  void Consume(const fdds::Log::Entry& entry) override {
    if (entry.kind != fdds::Log::Kind::Error) return;
    ErrorLines& e = SecurityErrorLines();
    std::lock_guard<std::mutex> lock(e.mutex);
    std::string text = entry.message;
    if (entry.context.category != nullptr) text = std::string(entry.context.category) + ": " + text;
    e.lines.emplace_back(e.count++, std::move(text));
    if (e.lines.size() > ErrorLines::kMaxLines) e.lines.pop_front();
  }
};

void RegisterSecurityErrorConsumer() {
  static std::once_flag once;
  std::call_once(once, [] {
    fdds::Log::RegisterConsumer(std::unique_ptr<fdds::LogConsumer>(new SecurityErrorConsumer));
  });
}

}  // namespace

void ApplySecurity(const SecurityFiles& files, const std::string& where,
                   fdds::DomainParticipantQos* qos) {
  const std::string pem_cert = "a PEM certificate (-----BEGIN CERTIFICATE-----)";
  const std::string ca = ReadSecurityFile(files.identity_ca, "identity_ca", where);
  RequireContains(ca, "-----BEGIN CERTIFICATE-----", files.identity_ca, "identity_ca", pem_cert);
  const std::string cert =
      ReadSecurityFile(files.identity_certificate, "identity_certificate", where);
  RequireContains(cert, "-----BEGIN CERTIFICATE-----", files.identity_certificate,
                  "identity_certificate", pem_cert);
  const std::string key = ReadSecurityFile(files.private_key, "private_key", where);
  RequireContains(key, "PRIVATE KEY-----", files.private_key, "private_key",
                  "a PEM private key (-----BEGIN ... PRIVATE KEY-----)");
  const std::string permissions_ca =
      ReadSecurityFile(files.permissions_ca, "permissions_ca", where);
  RequireContains(permissions_ca, "-----BEGIN CERTIFICATE-----", files.permissions_ca,
                  "permissions_ca", pem_cert);
  CheckIdentity(files, ca, cert, key);
  auto permissions_ca_cert =
      ReadSecurityCertificate(permissions_ca, files.permissions_ca, "permissions_ca");
  const std::string smime =
      "an S/MIME signed document (sign the XML with openssl smime -sign, as "
      "bringup/scripts/make_certificates.sh does)";
  for (const auto& [path, field] : {std::make_pair(files.governance, "governance"),
                                    std::make_pair(files.permissions, "permissions")}) {
    const std::string text = ReadSecurityFile(path, field, where);
    RequireContains(text, "MIME-Version:", path, field, smime);
    RequireContains(text, "pkcs7-signature", path, field, smime);
    CheckSignedDocument(text, path, field, permissions_ca_cert.get(), files.permissions_ca);
  }
  RegisterSecurityErrorConsumer();
  auto& properties = qos->properties().properties();
  auto set = [&properties](const std::string& name, const std::string& value) {
    properties.emplace_back(name, value);
  };
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", FileUri(files.identity_ca));
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", FileUri(files.identity_certificate));
  set("dds.sec.auth.builtin.PKI-DH.private_key", FileUri(files.private_key));
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", FileUri(files.permissions_ca));
  set("dds.sec.access.builtin.Access-Permissions.governance", FileUri(files.governance));
  set("dds.sec.access.builtin.Access-Permissions.permissions", FileUri(files.permissions));
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

std::string DescribeSecurityFiles(const SecurityFiles& files) {
  return "identity_ca " + files.identity_ca + ", identity_certificate " +
         files.identity_certificate + ", private_key " + files.private_key + ", permissions_ca " +
         files.permissions_ca + ", governance " + files.governance + ", permissions " +
         files.permissions;
}

size_t FastDdsErrorMark() {
  RegisterSecurityErrorConsumer();
  ErrorLines& e = SecurityErrorLines();
  std::lock_guard<std::mutex> lock(e.mutex);
  return e.count;
}

std::string FastDdsErrorsSince(size_t mark) {
  fdds::Log::Flush();
  ErrorLines& e = SecurityErrorLines();
  std::lock_guard<std::mutex> lock(e.mutex);
  std::string out;
  for (const auto& [index, text] : e.lines) {
    if (index < mark) continue;
    if (!out.empty()) out += "; ";
    out += text;
  }
  return out;
}

}  // namespace detail
}  // namespace rendezvous::dds
