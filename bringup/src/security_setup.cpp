// The team's DDS Security files (see security_setup.h).
#include "security_setup.h"

#include <chrono>
#include <filesystem>
#include <set>
#include <thread>

#include "process.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::cli {

std::string CertificateScript() {
  const std::filesystem::path installed = std::filesystem::path(ExecutableDir()) / ".." / "share" /
                                          "rendezvous" / "scripts" / "make_certificates.sh";
  if (std::filesystem::exists(installed)) return installed.lexically_normal().string();
  return RENDEZVOUS_CERTIFICATE_SCRIPT;
}

std::string PrepareTeamSecurity(const ExperimentConfig& cfg, const std::string& out,
                                const std::vector<uint32_t>& robots) {
  if (!cfg.security) return "";
  const std::string dir = std::filesystem::absolute(out + "/security").lexically_normal().string();
  std::filesystem::create_directories(dir);
  ChildProcess script;
  script.name = "make_certificates";
  script.argv = {"/bin/bash", CertificateScript(), "--rtps-protection",
                 cfg.security_rtps_protection, dir};
  for (uint32_t id : std::set<uint32_t>(robots.begin(), robots.end())) {
    script.argv.push_back(std::to_string(id));
  }
  script.log_path = dir + "/make_certificates.log";
  Spawn(&script);
  while (Poll(&script)) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  if (script.exit_code != 0) {
    throw Error(CertificateScript() + " exited with code " + std::to_string(script.exit_code) +
                " (experiment.security: see " + script.log_path + ")");
  }
  return dir;
}

}  // namespace rendezvous::cli
