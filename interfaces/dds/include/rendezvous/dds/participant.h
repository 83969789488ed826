// The process's one DDS participant, always on the localhost-only transport profile. Free of
// Fast DDS headers so component headers can hold a Participant& without pulling DDS in.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rendezvous/dds/topics.h"
#include "rendezvous/interfaces/wire_faults.h"

namespace rendezvous::dds {

/// A named byte-limited flow controller (Fast DDS FlowControllerDescriptor, FIFO scheduler),
/// registered when the participant is created; writers pick it by name
/// (WriterOptions::flow_controller) and then share its budget.
struct FlowControllerSpec {
  std::string name;
  int32_t max_bytes_per_period = 0;  ///< bytes per period on the wire, > 0
  uint64_t period_ms = 100;          ///< period in milliseconds, > 0
};

/// DDS Security with Fast DDS's built-in plugins (DDS Security 1.1: builtin.PKI-DH
/// authentication, builtin.Access-Permissions access control, builtin.AES-GCM-GMAC encryption).
/// Paths to PEM certificates / keys and S/MIME-signed XML documents, as
/// bringup/scripts/make_certificates.sh writes them. All empty: security off.
struct SecurityFiles {
  std::string identity_ca;           ///< PEM certificate of the CA that signs identities
  std::string identity_certificate;  ///< PEM certificate of this participant, signed by it
  std::string private_key;           ///< PEM private key of identity_certificate
  std::string permissions_ca;        ///< PEM certificate of the CA that signs the documents
  std::string governance;            ///< S/MIME-signed governance document (.p7s)
  std::string permissions;           ///< S/MIME-signed permissions document (.p7s)

  /// True when any path is set (then every path must be).
  bool enabled() const;
};

/// The files of robot `robot` in a folder written by make_certificates.sh: DIR/ca.pem (identity
/// and permissions CA), DIR/robotR/cert.pem, DIR/robotR/key.pem, DIR/governance.p7s,
/// DIR/permissions.p7s.
SecurityFiles TeamSecurityFiles(const std::string& dir, uint32_t robot);

struct ParticipantOptions {
  uint32_t domain_id = 0;               ///< DDS domain, 0..232 (UDP well-known ports must fit)
  std::vector<std::string> partitions;  ///< of this participant's default publisher/subscriber
  std::string name = "rendezvous";      ///< participant name shown in discovery
  std::string qos_file;                 ///< XML profiles; empty: QosFilePath()
  std::string profile = kLocalhostParticipantProfile;  ///< participant profile in qos_file
  std::vector<FlowControllerSpec> flow_controllers;    ///< registered at creation
  /// Count every UDP datagram this participant sends and receives (wire_traffic()). Needs a
  /// profile without shared memory (kLocalhostUdpParticipantProfile), whose bytes would
  /// bypass the count: the constructor throws ConfigError otherwise.
  bool count_wire_bytes = false;
  /// Faults on every UDP datagram this participant sends (loss, duplication, reordering,
  /// delay); none by default. Shared memory would carry samples around them, so a participant
  /// with faults drops the profile's SHM transport and talks UDP only.
  WireFaults wire_faults;
  /// Several hosts for real: this process runs in its own network namespace (one per robot,
  /// joined to the others' by veth links the experiment made) and the participant talks UDPv4
  /// on `host_address` alone (an address of one of the namespace's own interfaces), finding
  /// `host_peers` (the other namespaces' addresses, on the same link) by unicast. Refused in
  /// the host's network namespace, in one with a route through a gateway, and in one with any
  /// other address, so it can never reach a real network. Empty: the localhost-only profile.
  std::string host_address;
  std::vector<std::string> host_peers;
  /// DDS Security; off when empty. The transports stay the profile's (localhost only). A
  /// missing, unreadable or malformed file throws IoError / ConfigError naming it; Fast DDS
  /// refusing the files (e.g. a document not signed by permissions_ca) throws ConfigError with
  /// the files and Fast DDS's own error lines.
  SecurityFiles security;

  bool IsValid(std::string* why) const;
};

/// The QoS XML to load: $RENDEZVOUS_QOS_FILE if set, else the installed
/// <prefix>/share/rendezvous/qos/rendezvous_qos.xml if present, else the source tree's copy.
std::string QosFilePath();

/// Sent datagrams to one destination (address and port on 127.0.0.1).
struct WireDestination {
  std::string address;
  uint32_t port = 0;
  /// The discovered participant that listens there (its participant name); empty when none
  /// is known (e.g. discovery announcements to the initial peers' ports nobody uses).
  std::string participant;
  uint64_t bytes = 0;
  uint64_t datagrams = 0;
};

/// What a participant with count_wire_bytes put on and took off the wire: UDP payloads, i.e.
/// whole RTPS messages (headers, discovery, heartbeats, acknacks, resends); IP and UDP headers
/// (28 bytes per datagram) not included.
struct WireTraffic {
  bool counted = false;  ///< false: the participant does not count (all zero)
  uint64_t sent_bytes = 0, sent_datagrams = 0;
  uint64_t received_bytes = 0, received_datagrams = 0;
  std::vector<WireDestination> destinations;
};

namespace detail {
struct ParticipantState;
}

/// One per process. The constructor loads the QoS file, checks that the participant profile is
/// localhost-only (no builtin transports; SHM and UDPv4 whitelisted to 127.0.0.1; discovery by
/// unicast to 127.0.0.1, no multicast), creates the participant from it with the requested
/// domain id, and throws rendezvous::Error (ConfigError / IoError) naming the file, profile or
/// field on any failure. Writers and readers keep the underlying participant alive, so they may
/// outlive this object; the last one out deletes every DDS entity.
class Participant {
 public:
  explicit Participant(const ParticipantOptions& options);
  explicit Participant(uint32_t domain_id, std::vector<std::string> partitions = {});
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  uint32_t domain_id() const;
  const std::vector<std::string>& partitions() const;
  const std::string& qos_file() const;
  /// The security files this participant was created with (empty: security off); a
  /// component that opens another participant of the same process passes them on.
  const SecurityFiles& security() const;
  /// Topics currently alive (one per name, shared by every writer and reader on it).
  size_t topic_count() const;
  /// The datagrams counted so far (options.count_wire_bytes), by destination.
  WireTraffic wire_traffic() const;
  /// What options.wire_faults did so far (all zero without faults).
  WireFaultCounts wire_fault_counts() const;

  /// For Writer / Reader only.
  const std::shared_ptr<detail::ParticipantState>& state() const { return state_; }

 private:
  std::shared_ptr<detail::ParticipantState> state_;
};

}  // namespace rendezvous::dds
