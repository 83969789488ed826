// DDS Security on a participant (see security.h). Property names and values are those of Fast
// DDS 2.9's built-in plugins (DDS Security 1.1, Sec. 9.3.1 authentication, 9.4.1 access control,
// 9.5 cryptography).
#include "security.h"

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

std::string FileUri(const std::string& path) {
  return "file:" + std::filesystem::absolute(path).lexically_normal().string();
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
  RequireContains(ReadSecurityFile(files.identity_ca, "identity_ca", where),
                  "-----BEGIN CERTIFICATE-----", files.identity_ca, "identity_ca", pem_cert);
  RequireContains(ReadSecurityFile(files.identity_certificate, "identity_certificate", where),
                  "-----BEGIN CERTIFICATE-----", files.identity_certificate, "identity_certificate",
                  pem_cert);
  RequireContains(ReadSecurityFile(files.private_key, "private_key", where), "PRIVATE KEY-----",
                  files.private_key, "private_key",
                  "a PEM private key (-----BEGIN ... PRIVATE KEY-----)");
  RequireContains(ReadSecurityFile(files.permissions_ca, "permissions_ca", where),
                  "-----BEGIN CERTIFICATE-----", files.permissions_ca, "permissions_ca", pem_cert);
  const std::string smime =
      "an S/MIME signed document (sign the XML with openssl smime -sign, as "
      "bringup/scripts/make_certificates.sh does)";
  for (const auto& [path, field] : {std::make_pair(files.governance, "governance"),
                                    std::make_pair(files.permissions, "permissions")}) {
    const std::string text = ReadSecurityFile(path, field, where);
    RequireContains(text, "MIME-Version:", path, field, smime);
    RequireContains(text, "pkcs7-signature", path, field, smime);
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
