// DDS Security on a participant's QoS: file checks, the plugins' properties, and Fast DDS's own
// error lines for the exception when it refuses the files.
#pragma once

#include <cstddef>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <string>

#include "rendezvous/dds/participant.h"

namespace rendezvous::dds::detail {

/// Checks every file of `files` (readable, PEM certificate / private key, S/MIME document) and
/// adds the builtin.PKI-DH, builtin.Access-Permissions and builtin.AES-GCM-GMAC properties to
/// `qos`. Throws IoError / ConfigError naming the file; `where` names the options.
void ApplySecurity(const SecurityFiles& files, const std::string& where,
                   eprosima::fastdds::dds::DomainParticipantQos* qos);

/// The files, one per line, for an error message.
std::string DescribeSecurityFiles(const SecurityFiles& files);

/// Fast DDS's error log lines of this process, kept from the first call on.
size_t FastDdsErrorMark();
/// The error lines logged since `mark` (flushes the log first), "; "-joined.
std::string FastDdsErrorsSince(size_t mark);

}  // namespace rendezvous::dds::detail
