// WriterCore / ReaderCore: the untyped halves of Writer<T> / Reader<T>.
#include "rendezvous/dds/endpoints.h"

#include <atomic>
#include <cstdint>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <limits>
#include <mutex>
#include <thread>

#include "participant_state.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

eprosima::fastrtps::Duration_t ToDuration(std::chrono::milliseconds timeout) {
  const int64_t ms = std::max<int64_t>(0, timeout.count());
  return eprosima::fastrtps::Duration_t(static_cast<int32_t>(ms / 1000),
                                        static_cast<uint32_t>((ms % 1000) * 1000000));
}

template <class Predicate>
bool PollUntil(std::chrono::milliseconds timeout, Predicate done) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

// Fast DDS 2.9 XML can only express a flow-controlled writer through the legacy per-writer
// throughput controller, deprecated in favour of participant flow controllers that XML cannot
// name yet. These two helpers are the only places that touch it.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
bool HasLegacyThroughput(const fdds::DataWriterQos& qos) {
  const auto& controller = qos.throughput_controller();
  return controller.bytesPerPeriod != std::numeric_limits<uint32_t>::max() &&
         controller.periodMillisecs != 0;
}
std::pair<uint32_t, uint32_t> LegacyThroughput(const fdds::DataWriterQos& qos) {
  return {qos.throughput_controller().bytesPerPeriod, qos.throughput_controller().periodMillisecs};
}
void SetLegacyThroughput(fdds::DataWriterQos& qos, uint32_t bytes_per_period, uint32_t period_ms) {
  qos.throughput_controller(
      eprosima::fastrtps::rtps::ThroughputControllerDescriptor(bytes_per_period, period_ms));
}
#pragma GCC diagnostic pop

}  // namespace

bool WriterOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& message) {
    if (why != nullptr) *why = message;
    return false;
  };
  if (max_bytes_per_period < 0) return fail("max_bytes_per_period must be >= 0");
  if (max_bytes_per_period > 0 && period_ms == 0) return fail("period_ms must be > 0");
  if (period_ms > std::numeric_limits<uint32_t>::max()) return fail("period_ms too large");
  if (max_bytes_per_period > 0 && !flow_controller.empty()) {
    return fail("set either flow_controller or max_bytes_per_period, not both");
  }
  return true;
}

namespace detail {

// ----------------------------------------------------------------------------------- writer

struct WriterCore::State {
  std::shared_ptr<ParticipantState> participant;
  std::string topic_name;
  std::string profile;
  fdds::TypeSupport type;
  fdds::Topic* topic = nullptr;
  fdds::Publisher* publisher = nullptr;
  fdds::DataWriter* writer = nullptr;
  std::atomic<uint64_t> messages{0};
  std::atomic<uint64_t> bytes{0};

  ~State() {
    if (writer != nullptr) publisher->delete_datawriter(writer);
    if (publisher != nullptr) participant->ReleasePublisher(publisher);
    if (topic != nullptr) participant->ReleaseTopic(topic_name);
  }
};

WriterCore::WriterCore(const Participant& participant, const std::string& topic,
                       TypeFactory make_type, const WriterOptions& options)
    : state_(std::make_unique<State>()) {
  std::string why;
  if (!options.IsValid(&why)) throw ConfigError("WriterOptions for " + topic, why);
  State& s = *state_;
  s.participant = participant.state();
  s.topic_name = topic;
  s.topic = s.participant->AcquireTopic(topic, make_type);
  s.type = s.participant->participant->find_type(s.topic->get_type_name());
  s.publisher = s.participant->AcquirePublisher(options.partitions);

  const std::string& file = s.participant->qos_file;
  fdds::DataWriterQos qos = s.publisher->get_default_datawriter_qos();
  if (!options.profile.empty()) {
    if (s.publisher->get_datawriter_qos_from_profile(options.profile, qos) !=
        ReturnCode_t::RETCODE_OK) {
      throw ConfigError(file + ": data_writer profile '" + options.profile + "'",
                        "no such profile (asked for by the writer of " + topic + ")");
    }
    s.profile = options.profile;
  } else if (s.publisher->get_datawriter_qos_from_profile(topic, qos) == ReturnCode_t::RETCODE_OK) {
    s.profile = topic;
  } else if (s.publisher->get_datawriter_qos_from_profile(kDefaultWriterProfile, qos) ==
             ReturnCode_t::RETCODE_OK) {
    s.profile = kDefaultWriterProfile;
  } else {
    s.profile = "(Fast DDS default)";
  }

  if (!options.flow_controller.empty()) {
    const char* name = s.participant->FlowControllerName(options.flow_controller);
    if (name == nullptr) {
      throw ConfigError(
          "WriterOptions.flow_controller for " + topic,
          "'" + options.flow_controller + "' is not in ParticipantOptions::flow_controllers");
    }
    SetLegacyThroughput(qos, std::numeric_limits<uint32_t>::max(), 0);  // the named one wins
    qos.publish_mode().kind = fdds::ASYNCHRONOUS_PUBLISH_MODE;
    qos.publish_mode().flow_controller_name = name;
  } else if (options.max_bytes_per_period > 0) {
    SetLegacyThroughput(qos, static_cast<uint32_t>(options.max_bytes_per_period),
                        static_cast<uint32_t>(options.period_ms));
    qos.publish_mode().kind = fdds::ASYNCHRONOUS_PUBLISH_MODE;
  }
  if (HasLegacyThroughput(qos)) {
    if (qos.publish_mode().kind != fdds::ASYNCHRONOUS_PUBLISH_MODE) {
      throw ConfigError(file + ": data_writer profile '" + s.profile + "'",
                        "throughputController needs publishMode ASYNCHRONOUS");
    }
    const auto [bytes, period] = LegacyThroughput(qos);
    s.participant->ClaimLegacyThroughput(bytes, period, topic);
  }

  s.writer = s.publisher->create_datawriter(s.topic, qos);
  if (s.writer == nullptr) {
    throw ConfigError("writer " + topic + " (profile " + s.profile + ")",
                      "Fast DDS could not create it (see its log)");
  }
}

WriterCore::~WriterCore() = default;

bool WriterCore::Write(const void* sample) {
  void* data = const_cast<void*>(sample);  // Fast DDS 2.9 takes void* but does not modify it
  if (!state_->writer->write(data)) return false;
  state_->messages.fetch_add(1, std::memory_order_relaxed);
  state_->bytes.fetch_add(state_->type->getSerializedSizeProvider(data)(),
                          std::memory_order_relaxed);
  return true;
}

size_t WriterCore::matched_readers() const {
  fdds::PublicationMatchedStatus status;
  state_->writer->get_publication_matched_status(status);
  return static_cast<size_t>(std::max(0, status.current_count));
}

bool WriterCore::WaitForReaders(size_t count, std::chrono::milliseconds timeout) const {
  return PollUntil(timeout, [&] { return matched_readers() >= count; });
}

bool WriterCore::WaitForAcknowledgments(std::chrono::milliseconds timeout) const {
  return state_->writer->wait_for_acknowledgments(ToDuration(timeout)) == ReturnCode_t::RETCODE_OK;
}

uint64_t WriterCore::messages_sent() const { return state_->messages.load(); }
uint64_t WriterCore::bytes_sent() const { return state_->bytes.load(); }
const std::string& WriterCore::topic() const { return state_->topic_name; }
const std::string& WriterCore::profile() const { return state_->profile; }

// ----------------------------------------------------------------------------------- reader

struct ReaderCore::State : public fdds::DataReaderListener {
  std::shared_ptr<ParticipantState> participant;
  std::string topic_name;
  std::string profile;
  fdds::Topic* topic = nullptr;
  fdds::Subscriber* subscriber = nullptr;
  fdds::DataReader* reader = nullptr;
  std::atomic<uint64_t> received{0};

  // Callbacks run under callback_mutex and only while `ready`, so the destructor can stop them
  // before the reader goes.
  std::function<void()> on_data;
  std::mutex callback_mutex;
  bool ready = false;

  void on_data_available(fdds::DataReader* /*reader*/) override {
    std::lock_guard<std::mutex> lock(callback_mutex);
    if (ready && on_data) on_data();
  }

  ~State() override {
    {
      std::lock_guard<std::mutex> lock(callback_mutex);
      ready = false;
    }
    if (reader != nullptr) {
      reader->set_listener(nullptr);
      subscriber->delete_datareader(reader);
    }
    if (subscriber != nullptr) participant->ReleaseSubscriber(subscriber);
    if (topic != nullptr) participant->ReleaseTopic(topic_name);
  }
};

ReaderCore::ReaderCore(const Participant& participant, const std::string& topic,
                       TypeFactory make_type, const ReaderOptions& options,
                       std::function<void()> on_data)
    : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.participant = participant.state();
  s.topic_name = topic;
  s.on_data = std::move(on_data);
  s.topic = s.participant->AcquireTopic(topic, make_type);
  s.subscriber = s.participant->AcquireSubscriber(options.partitions);

  const std::string& file = s.participant->qos_file;
  fdds::DataReaderQos qos = s.subscriber->get_default_datareader_qos();
  if (!options.profile.empty()) {
    if (s.subscriber->get_datareader_qos_from_profile(options.profile, qos) !=
        ReturnCode_t::RETCODE_OK) {
      throw ConfigError(file + ": data_reader profile '" + options.profile + "'",
                        "no such profile (asked for by the reader of " + topic + ")");
    }
    s.profile = options.profile;
  } else if (s.subscriber->get_datareader_qos_from_profile(topic, qos) ==
             ReturnCode_t::RETCODE_OK) {
    s.profile = topic;
  } else if (s.subscriber->get_datareader_qos_from_profile(kDefaultReaderProfile, qos) ==
             ReturnCode_t::RETCODE_OK) {
    s.profile = kDefaultReaderProfile;
  } else {
    s.profile = "(Fast DDS default)";
  }

  const bool listen = static_cast<bool>(s.on_data);
  s.reader = s.subscriber->create_datareader(
      s.topic, qos, listen ? &s : nullptr,
      listen ? fdds::StatusMask::data_available() : fdds::StatusMask::none());
  if (s.reader == nullptr) {
    throw ConfigError("reader " + topic + " (profile " + s.profile + ")",
                      "Fast DDS could not create it (see its log)");
  }
  if (listen) {
    // Samples that arrived before `ready` (transient-local history) were not dispatched.
    std::lock_guard<std::mutex> lock(s.callback_mutex);
    s.ready = true;
    if (s.reader->get_unread_count() > 0) s.on_data();
  }
}

ReaderCore::~ReaderCore() = default;

bool ReaderCore::TakeNext(void* sample) {
  fdds::SampleInfo info;
  while (state_->reader->take_next_sample(sample, &info) == ReturnCode_t::RETCODE_OK) {
    if (info.valid_data) {
      state_->received.fetch_add(1, std::memory_order_relaxed);
      return true;
    }
  }
  return false;
}

size_t ReaderCore::matched_writers() const {
  fdds::SubscriptionMatchedStatus status;
  state_->reader->get_subscription_matched_status(status);
  return static_cast<size_t>(std::max(0, status.current_count));
}

bool ReaderCore::WaitForWriters(size_t count, std::chrono::milliseconds timeout) const {
  return PollUntil(timeout, [&] { return matched_writers() >= count; });
}

bool ReaderCore::WaitForData(std::chrono::milliseconds timeout) const {
  return state_->reader->wait_for_unread_message(ToDuration(timeout));
}

uint64_t ReaderCore::messages_received() const { return state_->received.load(); }
const std::string& ReaderCore::topic() const { return state_->topic_name; }
const std::string& ReaderCore::profile() const { return state_->profile; }

}  // namespace detail
}  // namespace rendezvous::dds
