// Internal: the Fast DDS objects behind a Participant, shared by its writers and readers.
#pragma once

#include <deque>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>

#include "counting_transport.h"
#include "fault_transport.h"
#include "rendezvous/dds/endpoints.h"
#include "rendezvous/dds/participant.h"

namespace rendezvous::dds::detail {

struct ParticipantState {
  ParticipantOptions options;
  std::string qos_file;
  // Kept so the factory outlives the participant.
  std::shared_ptr<eprosima::fastdds::dds::DomainParticipantFactory> factory;
  eprosima::fastdds::dds::DomainParticipant* participant = nullptr;

  /// Fast DDS 2.9 keeps flow controller names as const char*: they live here, as long as the
  /// participant (a deque never moves its elements).
  std::deque<std::string> flow_controller_names;

  /// options.count_wire_bytes: the counter shared with the transport, and the listener that
  /// names the locators of discovered participants (declared after `participant`'s users:
  /// both outlive it, the destructor deletes the participant first).
  std::shared_ptr<WireCounter> wire;
  /// options.wire_faults: the faults' random stream and counts, shared with the transport.
  std::shared_ptr<FaultState> faults;
  std::unique_ptr<eprosima::fastdds::dds::DomainParticipantListener> discovery_listener;

  ~ParticipantState();

  /// The topic `name` with the type `make_type` makes, created on first use; throws ConfigError
  /// when the name is already used with another type. Each call needs one ReleaseTopic.
  eprosima::fastdds::dds::Topic* AcquireTopic(const std::string& name, TypeFactory make_type);
  void ReleaseTopic(const std::string& name);
  size_t topic_count() const;

  /// The default publisher / subscriber (the participant's partitions), created on first use;
  /// or, for non-empty `partitions`, a new one. Release deletes all but the defaults.
  eprosima::fastdds::dds::Publisher* AcquirePublisher(const std::vector<std::string>& partitions);
  void ReleasePublisher(eprosima::fastdds::dds::Publisher* publisher);
  eprosima::fastdds::dds::Subscriber* AcquireSubscriber(const std::vector<std::string>& partitions);
  void ReleaseSubscriber(eprosima::fastdds::dds::Subscriber* subscriber);

  /// A named flow controller's name as Fast DDS holds it; nullptr when not registered.
  const char* FlowControllerName(const std::string& name) const;

  /// Fast DDS 2.9 has one legacy throughput controller per participant (see WriterOptions):
  /// the first writer to use one fixes its numbers; throws ConfigError for different ones.
  void ClaimLegacyThroughput(uint32_t bytes_per_period, uint32_t period_ms,
                             const std::string& topic);

 private:
  struct TopicEntry {
    eprosima::fastdds::dds::Topic* topic = nullptr;
    std::string type_name;
    int users = 0;
  };
  mutable std::mutex mutex_;
  std::map<std::string, TopicEntry> topics_;
  eprosima::fastdds::dds::Publisher* default_publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* default_subscriber_ = nullptr;
  std::optional<std::pair<uint32_t, uint32_t>> legacy_throughput_;
  std::string legacy_throughput_topic_;
};

}  // namespace rendezvous::dds::detail
