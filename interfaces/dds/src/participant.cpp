// Participant: loads the QoS file, enforces the localhost-only profile, owns the DDS entities.
#include "rendezvous/dds/participant.h"

#include <arpa/inet.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <ifaddrs.h>
#include <net/if.h>

#include <algorithm>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/flowcontrol/FlowControllerDescriptor.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "participant_state.h"
#include "rendezvous/interfaces/errors.h"
#include "security.h"

namespace rendezvous::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::rtps::LocatorList_t;
using eprosima::fastrtps::types::ReturnCode_t;

// With Fast DDS's default port parameters (7400 + 250 * domain + offsets) the UDP ports of
// domains above 232 do not fit in 16 bits.
constexpr uint32_t kMaxDomainId = 232;

bool IsLoopbackAddress(const std::string& address) { return address.rfind("127.", 0) == 0; }

// True when `locator` stays on this host: shared memory, or UDPv4 on 127.0.0.0/8.
bool IsLocalLocator(const Locator_t& locator) {
  if (locator.kind == LOCATOR_KIND_SHM) return true;
  return locator.kind == LOCATOR_KIND_UDPv4 && IsLoopbackAddress(IPLocator::toIPv4string(locator));
}

std::string Describe(const Locator_t& locator) {
  std::ostringstream out;
  out << locator;
  return out.str();
}

void CheckLocalList(const LocatorList_t& list, const std::string& where, const std::string& field) {
  for (const Locator_t& locator : list) {
    if (!IsLocalLocator(locator)) {
      throw ConfigError(where + " " + field,
                        Describe(locator) + " is not on 127.0.0.1 (localhost-only rule)");
    }
  }
}

// The hard network rule: a participant talks to this host only. Throws ConfigError naming the
// offending field of the profile.
void CheckLocalhostOnly(const fdds::DomainParticipantQos& qos, const std::string& where) {
  const auto& transport = qos.transport();
  if (transport.use_builtin_transports) {
    throw ConfigError(where + " useBuiltinTransports",
                      "must be false: the builtin transports use every interface");
  }
  if (transport.user_transports.empty()) {
    throw ConfigError(where + " userTransports", "no transport (expected SHM and UDPv4)");
  }
  for (const auto& descriptor : transport.user_transports) {
    if (dynamic_cast<const eprosima::fastdds::rtps::SharedMemTransportDescriptor*>(
            descriptor.get()) != nullptr) {
      continue;
    }
    const auto* udp =
        dynamic_cast<const eprosima::fastdds::rtps::UDPv4TransportDescriptor*>(descriptor.get());
    if (udp == nullptr) {
      throw ConfigError(where + " userTransports",
                        "only SHM and UDPv4 transports are allowed (localhost-only rule)");
    }
    if (udp->interfaceWhiteList.empty()) {
      throw ConfigError(where + " interfaceWhiteList",
                        "the UDPv4 transport must be whitelisted to 127.0.0.1");
    }
    for (const std::string& address : udp->interfaceWhiteList) {
      if (!IsLoopbackAddress(address)) {
        throw ConfigError(where + " interfaceWhiteList",
                          address + " is not 127.0.0.1 (localhost-only rule)");
      }
    }
  }
  const auto& wire = qos.wire_protocol();
  if (wire.builtin.discovery_config.discoveryProtocol !=
      eprosima::fastrtps::rtps::DiscoveryProtocol_t::SIMPLE) {
    throw ConfigError(where + " discoveryProtocol", "must be SIMPLE (unicast to 127.0.0.1)");
  }
  if (!wire.builtin.metatrafficMulticastLocatorList.empty()) {
    throw ConfigError(where + " metatrafficMulticastLocatorList",
                      "must be empty: discovery is unicast only");
  }
  if (!wire.default_multicast_locator_list.empty()) {
    throw ConfigError(where + " defaultMulticastLocatorList", "must be empty: no multicast");
  }
  // An empty unicast list makes Fast DDS fall back to its defaults, multicast included.
  if (wire.builtin.metatrafficUnicastLocatorList.empty()) {
    throw ConfigError(where + " metatrafficUnicastLocatorList",
                      "must list 127.0.0.1 (an empty list means the multicast defaults)");
  }
  if (wire.builtin.initialPeersList.empty()) {
    throw ConfigError(where + " initialPeersList",
                      "must list 127.0.0.1 (without multicast nothing is discovered otherwise)");
  }
  CheckLocalList(wire.builtin.metatrafficUnicastLocatorList, where,
                 "metatrafficUnicastLocatorList");
  CheckLocalList(wire.builtin.initialPeersList, where, "initialPeersList");
  CheckLocalList(wire.default_unicast_locator_list, where, "defaultUnicastLocatorList");
}

// Fast DDS 2.9 only logs "All whitelist interfaces were filtered out" when 127.0.0.1 is not
// up, then runs without UDP: no discovery, no error. Say so instead.
void CheckLoopbackUp() {
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return;  // cannot tell; let Fast DDS try
  bool up = false;
  for (const ifaddrs* it = list; it != nullptr && !up; it = it->ifa_next) {
    if (it->ifa_addr == nullptr || it->ifa_addr->sa_family != AF_INET) continue;
    const auto* address = reinterpret_cast<const sockaddr_in*>(it->ifa_addr);
    up = (it->ifa_flags & IFF_UP) != 0 && address->sin_addr.s_addr == htonl(INADDR_LOOPBACK);
  }
  freeifaddrs(list);
  if (!up) {
    throw Error(
        "no network interface with 127.0.0.1 is up, so the localhost-only participant "
        "cannot discover anyone (in a fresh network namespace: ip link set lo up)");
  }
}

// Records where each discovered participant listens, to name the destinations of the counted
// datagrams.
class DiscoveryListener : public fdds::DomainParticipantListener {
 public:
  explicit DiscoveryListener(std::shared_ptr<detail::WireCounter> counter)
      : counter_(std::move(counter)) {}
  void on_participant_discovery(
      fdds::DomainParticipant*,
      eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    const std::string name = info.info.m_participantName.to_string();
    std::lock_guard<std::mutex> lock(counter_->mutex);
    for (const auto* list :
         {&info.info.metatraffic_locators.unicast, &info.info.default_locators.unicast}) {
      for (const Locator_t& l : *list) {
        if (l.kind == LOCATOR_KIND_UDPv4)
          counter_->listener_of[{IPLocator::toIPv4string(l), l.port}] = name;
      }
    }
  }

 private:
  std::shared_ptr<detail::WireCounter> counter_;
};

// Wraps each UDPv4 transport of `qos` in a counting transport; throws when shared memory (not
// counted) is among the transports.
std::shared_ptr<detail::WireCounter> CountWireBytes(fdds::DomainParticipantQos* qos,
                                                    const std::string& where) {
  auto counter = std::make_shared<detail::WireCounter>();
  for (auto& descriptor : qos->transport().user_transports) {
    if (dynamic_cast<const eprosima::fastdds::rtps::SharedMemTransportDescriptor*>(
            descriptor.get()) != nullptr) {
      throw ConfigError(
          where + " userTransports",
          "count_wire_bytes needs a profile without SHM (its bytes would bypass the count): use " +
              std::string(kLocalhostUdpParticipantProfile));
    }
    descriptor = std::make_shared<detail::CountingTransportDescriptor>(descriptor, counter);
  }
  return counter;
}

// Takes the shared-memory transports off `qos` (samples over them would bypass `what`) and
// returns the remaining ones; throws ConfigError naming `field` when none is left.
std::vector<std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface>>&
DropSharedMemory(fdds::DomainParticipantQos* qos, const std::string& field,
                 const std::string& what) {
  auto& transports = qos->transport().user_transports;
  transports.erase(
      std::remove_if(
          transports.begin(), transports.end(),
          [](const auto& d) {
            return dynamic_cast<const eprosima::fastdds::rtps::SharedMemTransportDescriptor*>(
                       d.get()) != nullptr;
          }),
      transports.end());
  if (transports.empty()) throw ConfigError(field, what + " needs a UDPv4 transport");
  return transports;
}

// Drops the profile's shared-memory transport (it would carry samples around the faults) and
// wraps each UDPv4 transport in a faulty one.
std::shared_ptr<detail::FaultState> InjectWireFaults(fdds::DomainParticipantQos* qos,
                                                     const WireFaults& faults,
                                                     const std::string& where) {
  auto& transports = DropSharedMemory(qos, where + " userTransports", "wire_faults");
  auto state = std::make_shared<detail::FaultState>(faults);
  for (auto& descriptor : transports) {
    descriptor = std::make_shared<detail::FaultTransportDescriptor>(descriptor, state);
  }
  return state;
}

// Why this process's network namespace may reach beyond its own link, or "" when it cannot:
// it is not the host's (when /proc/1 can be read), it has no route through a gateway (no
// default route), and its only IPv4 address besides loopback is `address`.
std::string WhyNotIsolated(const std::string& address) {
  std::error_code ec1, ec2;
  const auto self = std::filesystem::read_symlink("/proc/self/ns/net", ec1);
  const auto init = std::filesystem::read_symlink("/proc/1/ns/net", ec2);
  if (!ec1 && !ec2 && self == init) return "this process is in the host's network namespace";
  std::ifstream routes("/proc/self/net/route");
  if (!routes) return "cannot read /proc/self/net/route";
  std::string line;
  std::getline(routes, line);  // header
  while (std::getline(routes, line)) {
    std::istringstream f(line);
    std::string iface, destination, gateway;
    if (!(f >> iface >> destination >> gateway)) continue;
    if (destination == "00000000" || gateway != "00000000") {
      return "this namespace has a route beyond its link (" + iface + ")";
    }
  }
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return "cannot list the namespace's interfaces";
  std::string other;
  for (const ifaddrs* it = list; it != nullptr; it = it->ifa_next) {
    if (it->ifa_addr == nullptr || it->ifa_addr->sa_family != AF_INET) continue;
    if ((it->ifa_flags & IFF_LOOPBACK) != 0) continue;
    char text[INET_ADDRSTRLEN] = {};
    inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in*>(it->ifa_addr)->sin_addr, text,
              sizeof(text));
    if (address != text) other = std::string(it->ifa_name) + " has " + text;
  }
  freeifaddrs(list);
  if (!other.empty()) return "this namespace has another address (" + other + ")";
  return "";
}

// The netmask of the interface that holds `address` in this namespace, or 0 when none does
// (loopback excluded: a host address is a link's).
uint32_t NetmaskOfLocalAddress(const std::string& address) {
  in_addr want{};
  if (inet_pton(AF_INET, address.c_str(), &want) != 1) return 0;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return 0;
  uint32_t mask = 0;
  for (const ifaddrs* it = list; it != nullptr; it = it->ifa_next) {
    if (it->ifa_addr == nullptr || it->ifa_addr->sa_family != AF_INET) continue;
    if ((it->ifa_flags & IFF_LOOPBACK) != 0 || it->ifa_netmask == nullptr) continue;
    if (reinterpret_cast<const sockaddr_in*>(it->ifa_addr)->sin_addr.s_addr == want.s_addr) {
      mask = reinterpret_cast<const sockaddr_in*>(it->ifa_netmask)->sin_addr.s_addr;
    }
  }
  freeifaddrs(list);
  return mask;
}

// ParticipantOptions::host_address: UDPv4 on that address only, discovery by unicast to the
// peers on the same link. Throws ConfigError naming the option.
void UseNamespaceHost(fdds::DomainParticipantQos* qos, const ParticipantOptions& options) {
  const std::string why = WhyNotIsolated(options.host_address);
  if (!why.empty()) {
    throw ConfigError(
        "host_address",
        "only inside an isolated network namespace (the experiment's own hosts): " + why);
  }
  const uint32_t mask = NetmaskOfLocalAddress(options.host_address);
  if (mask == 0) {
    throw ConfigError("host_address",
                      options.host_address + " is not an address of this namespace's interfaces");
  }
  in_addr own{};
  inet_pton(AF_INET, options.host_address.c_str(), &own);
  // The profile holds SHM and UDPv4 only (CheckLocalhostOnly): what stays is UDPv4.
  auto& transports = DropSharedMemory(qos, "host_address", "host_address");
  for (auto& d : transports) {
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(
        *static_cast<const eprosima::fastdds::rtps::UDPv4TransportDescriptor*>(d.get()));
    udp->interfaceWhiteList = {options.host_address};
    d = udp;
  }
  auto locator = [](const std::string& address) {
    Locator_t l;
    l.kind = LOCATOR_KIND_UDPv4;
    IPLocator::setIPv4(l, address);
    return l;
  };
  auto& builtin = qos->wire_protocol().builtin;
  builtin.metatrafficUnicastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.push_back(locator(options.host_address));
  builtin.initialPeersList.clear();
  builtin.initialPeersList.push_back(locator(options.host_address));
  for (const std::string& peer : options.host_peers) {
    in_addr p{};
    if (inet_pton(AF_INET, peer.c_str(), &p) != 1) {
      throw ConfigError("host_peers", peer + " is not an IPv4 address");
    }
    if ((p.s_addr & mask) != (own.s_addr & mask)) {
      throw ConfigError("host_peers",
                        peer + " is not on " + options.host_address + "'s link (its subnet)");
    }
    builtin.initialPeersList.push_back(locator(peer));
  }
  qos->wire_protocol().default_unicast_locator_list.clear();
}

void CheckOptions(const ParticipantOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw ConfigError("ParticipantOptions", why);
}

}  // namespace

bool ParticipantOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& message) {
    if (why != nullptr) *why = message;
    return false;
  };
  if (domain_id > kMaxDomainId) {
    return fail("domain_id " + std::to_string(domain_id) + " above " +
                std::to_string(kMaxDomainId));
  }
  if (profile.empty()) return fail("profile is empty");
  for (size_t i = 0; i < flow_controllers.size(); ++i) {
    const FlowControllerSpec& spec = flow_controllers[i];
    const std::string field = "flow_controllers[" + std::to_string(i) + "]";
    if (spec.name.empty()) return fail(field + ".name is empty");
    if (spec.max_bytes_per_period <= 0) return fail(field + ".max_bytes_per_period must be > 0");
    if (spec.period_ms == 0) return fail(field + ".period_ms must be > 0");
    for (size_t j = 0; j < i; ++j) {
      if (flow_controllers[j].name == spec.name) return fail(field + ".name repeats " + spec.name);
    }
  }
  std::string faults_why;
  if (!wire_faults.IsValid(&faults_why)) return fail("wire_faults: " + faults_why);
  return true;
}

std::string QosFilePath() {
  const char* env = std::getenv(kQosFileEnv);
  if (env != nullptr && env[0] != '\0') return env;
  const std::string installed = RENDEZVOUS_QOS_INSTALL_FILE;
  if (std::ifstream(installed).good()) return installed;
  return RENDEZVOUS_QOS_SOURCE_FILE;
}

Participant::Participant(uint32_t domain_id, std::vector<std::string> partitions)
    : Participant([&] {
        ParticipantOptions options;
        options.domain_id = domain_id;
        options.partitions = std::move(partitions);
        return options;
      }()) {}

Participant::Participant(const ParticipantOptions& options) {
  CheckOptions(options);
  auto state = std::make_shared<detail::ParticipantState>();
  state->options = options;
  state->qos_file = options.qos_file.empty() ? QosFilePath() : options.qos_file;
  const std::string& file = state->qos_file;
  const std::string where = file + ": participant profile '" + options.profile + "'";

  if (!std::ifstream(file).good()) {
    throw IoError(file + ": cannot open the QoS profiles file (set " + kQosFileEnv + ")");
  }
  state->factory = fdds::DomainParticipantFactory::get_shared_instance();
  if (state->factory->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK) {
    throw ConfigError(file,
                      "Fast DDS rejected the QoS profiles (its XMLPARSER log names the element)");
  }
  fdds::DomainParticipantQos qos;
  if (state->factory->get_participant_qos_from_profile(options.profile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw ConfigError(where, "no such participant profile");
  }
  CheckLocalhostOnly(qos, where);
  CheckLoopbackUp();
  // Before the counting and faulty transports wrap the UDPv4 one.
  if (!options.host_address.empty()) UseNamespaceHost(&qos, options);

  qos.name(options.name);
  for (const FlowControllerSpec& spec : options.flow_controllers) {
    state->flow_controller_names.push_back(spec.name);
    auto descriptor = std::make_shared<eprosima::fastdds::rtps::FlowControllerDescriptor>();
    descriptor->name = state->flow_controller_names.back().c_str();
    descriptor->max_bytes_per_period = spec.max_bytes_per_period;
    descriptor->period_ms = spec.period_ms;
    qos.flow_controllers().push_back(descriptor);
  }
  const bool secured = options.security.enabled();
  if (secured) detail::ApplySecurity(options.security, where, &qos);
  const size_t log_mark = secured ? detail::FastDdsErrorMark() : 0;
  if (options.count_wire_bytes) {
    state->wire = CountWireBytes(&qos, where);
    state->discovery_listener = std::make_unique<DiscoveryListener>(state->wire);
  }
  // Outside the count: a dropped datagram never reaches the socket, a duplicate does twice.
  if (options.wire_faults.Any()) {
    state->faults = InjectWireFaults(&qos, options.wire_faults, where);
  }
  // The profile's transports and discovery, the caller's domain. The listener gets participant
  // discovery only (no status in the mask: readers' data stays with their own listeners).
  state->participant = state->factory->create_participant(
      options.domain_id, qos, state->discovery_listener.get(), fdds::StatusMask::none());
  if (state->participant == nullptr && secured) {
    throw ConfigError(where, "Fast DDS refused the DDS Security files (" +
                                 detail::DescribeSecurityFiles(options.security) +
                                 "): " + detail::FastDdsErrorsSince(log_mark));
  }
  if (state->participant == nullptr) {
    throw ConfigError(where, "Fast DDS could not create a participant on domain " +
                                 std::to_string(options.domain_id) + " (see its log)");
  }
  state_ = std::move(state);
}

Participant::~Participant() = default;

uint32_t Participant::domain_id() const { return state_->options.domain_id; }
const std::vector<std::string>& Participant::partitions() const {
  return state_->options.partitions;
}
const std::string& Participant::qos_file() const { return state_->qos_file; }
const SecurityFiles& Participant::security() const { return state_->options.security; }
size_t Participant::topic_count() const { return state_->topic_count(); }

WireTraffic Participant::wire_traffic() const {
  WireTraffic w;
  if (!state_->wire) return w;
  detail::WireCounter& c = *state_->wire;
  std::lock_guard<std::mutex> lock(c.mutex);
  w.counted = true;
  w.sent_bytes = c.sent.bytes;
  w.sent_datagrams = c.sent.datagrams;
  w.received_bytes = c.received.bytes;
  w.received_datagrams = c.received.datagrams;
  for (const auto& [to, n] : c.sent_to) {
    WireDestination d;
    d.address = to.first;
    d.port = to.second;
    if (auto it = c.listener_of.find(to); it != c.listener_of.end()) d.participant = it->second;
    d.bytes = n.bytes;
    d.datagrams = n.datagrams;
    w.destinations.push_back(d);
  }
  return w;
}

WireFaultCounts Participant::wire_fault_counts() const {
  return state_->faults ? state_->faults->Counts() : WireFaultCounts{};
}

namespace detail {

ParticipantState::~ParticipantState() {
  if (participant == nullptr) return;
  participant->delete_contained_entities();
  factory->delete_participant(participant);
}

eprosima::fastdds::dds::Topic* ParticipantState::AcquireTopic(const std::string& name,
                                                              TypeFactory make_type) {
  fdds::TypeSupport type(make_type());
  const std::string type_name = type.get_type_name();
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = topics_.find(name);
  if (it != topics_.end()) {
    if (it->second.type_name != type_name) {
      throw ConfigError("topic " + name,
                        "already used with type " + it->second.type_name + ", not " + type_name);
    }
    ++it->second.users;
    return it->second.topic;
  }
  if (participant->find_type(type_name).empty() &&
      type.register_type(participant) != ReturnCode_t::RETCODE_OK) {
    throw ConfigError("topic " + name, "Fast DDS could not register type " + type_name);
  }
  fdds::Topic* topic = participant->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) {
    throw ConfigError("topic " + name, "Fast DDS could not create it (see its log)");
  }
  topics_[name] = TopicEntry{topic, type_name, 1};
  return topic;
}

void ParticipantState::ReleaseTopic(const std::string& name) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = topics_.find(name);
  if (it == topics_.end() || --it->second.users > 0) return;
  participant->delete_topic(it->second.topic);
  topics_.erase(it);
}

size_t ParticipantState::topic_count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return topics_.size();
}

eprosima::fastdds::dds::Publisher* ParticipantState::AcquirePublisher(
    const std::vector<std::string>& partitions) {
  std::lock_guard<std::mutex> lock(mutex_);
  const bool is_default = partitions.empty();
  if (is_default && default_publisher_ != nullptr) return default_publisher_;
  fdds::PublisherQos qos = participant->get_default_publisher_qos();
  for (const std::string& partition : is_default ? options.partitions : partitions) {
    qos.partition().push_back(partition.c_str());
  }
  fdds::Publisher* publisher = participant->create_publisher(qos);
  if (publisher == nullptr) throw ConfigError("publisher", "Fast DDS could not create it");
  if (is_default) default_publisher_ = publisher;
  return publisher;
}

void ParticipantState::ReleasePublisher(eprosima::fastdds::dds::Publisher* publisher) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (publisher != default_publisher_) participant->delete_publisher(publisher);
}

eprosima::fastdds::dds::Subscriber* ParticipantState::AcquireSubscriber(
    const std::vector<std::string>& partitions) {
  std::lock_guard<std::mutex> lock(mutex_);
  const bool is_default = partitions.empty();
  if (is_default && default_subscriber_ != nullptr) return default_subscriber_;
  fdds::SubscriberQos qos = participant->get_default_subscriber_qos();
  for (const std::string& partition : is_default ? options.partitions : partitions) {
    qos.partition().push_back(partition.c_str());
  }
  fdds::Subscriber* subscriber = participant->create_subscriber(qos);
  if (subscriber == nullptr) throw ConfigError("subscriber", "Fast DDS could not create it");
  if (is_default) default_subscriber_ = subscriber;
  return subscriber;
}

void ParticipantState::ReleaseSubscriber(eprosima::fastdds::dds::Subscriber* subscriber) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (subscriber != default_subscriber_) participant->delete_subscriber(subscriber);
}

const char* ParticipantState::FlowControllerName(const std::string& name) const {
  for (const std::string& known : flow_controller_names) {
    if (known == name) return known.c_str();
  }
  return nullptr;
}

void ParticipantState::ClaimLegacyThroughput(uint32_t bytes_per_period, uint32_t period_ms,
                                             const std::string& topic) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!legacy_throughput_) {
    legacy_throughput_ = std::make_pair(bytes_per_period, period_ms);
    legacy_throughput_topic_ = topic;
    return;
  }
  if (legacy_throughput_->first != bytes_per_period || legacy_throughput_->second != period_ms) {
    throw ConfigError(
        "writer " + topic + " throughput limit",
        std::to_string(bytes_per_period) + " bytes / " + std::to_string(period_ms) +
            " ms differs from the " + std::to_string(legacy_throughput_->first) + " bytes / " +
            std::to_string(legacy_throughput_->second) + " ms of " + legacy_throughput_topic_ +
            ": Fast DDS 2.9 shares one per-writer throughput controller per participant; use "
            "ParticipantOptions::flow_controllers for distinct budgets");
  }
}

}  // namespace detail
}  // namespace rendezvous::dds
