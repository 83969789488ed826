// DDS Security for an experiment (experiment.security): the team's certificates, made by
// bringup/scripts/make_certificates.sh in the output folder.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "experiment.h"

namespace rendezvous::cli {

/// The script that makes the certificates: the installed share/rendezvous/scripts copy next to
/// this executable's prefix, else the source tree's.
std::string CertificateScript();

/// "" when cfg.security is off. Otherwise runs make_certificates.sh for `robots` into
/// OUT/security (its log: OUT/security/make_certificates.log) and returns that folder, for the
/// containers' --security. Throws Error naming the script and its log when it fails.
std::string PrepareTeamSecurity(const ExperimentConfig& cfg, const std::string& out,
                                const std::vector<uint32_t>& robots);

}  // namespace rendezvous::cli
