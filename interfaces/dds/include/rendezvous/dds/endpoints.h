// Typed RAII writers and readers on a Participant. Include it only from the .cpp files that talk
// DDS, next to the generated <rendezvous/msg/<area>PubSubTypes.h> of the types they use:
//   dds::Writer<msg::dds_::DgsIterate_PubSubType> writer(participant, dds::kDgsIterateTopic);
#pragma once

#include <fastcdr/exceptions/Exception.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rendezvous/dds/participant.h"

namespace eprosima::fastdds::dds {
class TopicDataType;
}
namespace eprosima::fastrtps::rtps {
struct SerializedPayload_t;
}

namespace rendezvous::dds {

struct WriterOptions {
  /// XML data_writer profile. Empty: the profile named after the topic if the file has one,
  /// else kDefaultWriterProfile. A profile named here must exist.
  std::string profile;
  /// Non-empty: this writer gets its own publisher in these partitions instead of the
  /// participant's default publisher.
  std::vector<std::string> partitions;
  /// A ParticipantOptions::flow_controllers name: publish asynchronously through it (writers
  /// naming one controller share its budget).
  std::string flow_controller;
  /// > 0: publish asynchronously, at most this many bytes per period_ms. Fast DDS 2.9 backs it
  /// with its legacy per-writer throughput controller, which it registers once per participant:
  /// every writer with such a limit (set here or by an XML <throughputController>) shares one
  /// budget, so all of them must ask for the same numbers (else the constructor throws
  /// ConfigError). Distinct budgets: use named flow controllers.
  int32_t max_bytes_per_period = 0;
  uint64_t period_ms = 100;  ///< period of max_bytes_per_period, milliseconds

  bool IsValid(std::string* why) const;
};

struct ReaderOptions {
  /// XML data_reader profile. Empty: the topic's profile if present, else kDefaultReaderProfile.
  std::string profile;
  /// Non-empty: own subscriber in these partitions instead of the participant's default one.
  std::vector<std::string> partitions;
};

namespace detail {

using TypeFactory = eprosima::fastdds::dds::TopicDataType* (*)();

/// The generated type support, except that a payload Fast CDR refuses with an exception other
/// than "not enough memory" (an encapsulation kind it does not know, a boolean byte other than 0
/// or 1, ...) is refused like a truncated one: deserialize returns false and the reader drops
/// the sample, instead of the exception escaping into Fast DDS's reception thread.
template <class PubSubType>
class CheckedType : public PubSubType {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return PubSubType::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }
};

template <class PubSubType>
eprosima::fastdds::dds::TopicDataType* MakeType() {
  return new CheckedType<PubSubType>();
}

/// Untyped writer: everything but the sample type. Throws rendezvous::Error on failure.
class WriterCore {
 public:
  WriterCore(const Participant& participant, const std::string& topic, TypeFactory make_type,
             const WriterOptions& options);
  ~WriterCore();
  WriterCore(const WriterCore&) = delete;
  WriterCore& operator=(const WriterCore&) = delete;

  bool Write(const void* sample);
  size_t matched_readers() const;
  bool WaitForReaders(size_t count, std::chrono::milliseconds timeout) const;
  bool WaitForAcknowledgments(std::chrono::milliseconds timeout) const;
  uint64_t messages_sent() const;
  uint64_t bytes_sent() const;
  const std::string& topic() const;
  const std::string& profile() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// Untyped reader. `on_data` (may be empty) runs on a Fast DDS thread when samples arrive.
class ReaderCore {
 public:
  ReaderCore(const Participant& participant, const std::string& topic, TypeFactory make_type,
             const ReaderOptions& options, std::function<void()> on_data);
  ~ReaderCore();
  ReaderCore(const ReaderCore&) = delete;
  ReaderCore& operator=(const ReaderCore&) = delete;

  /// Takes the next valid sample into `sample` (an object of the reader's type).
  bool TakeNext(void* sample);
  size_t matched_writers() const;
  bool WaitForWriters(size_t count, std::chrono::milliseconds timeout) const;
  /// True when an unread sample is available within `timeout`.
  bool WaitForData(std::chrono::milliseconds timeout) const;
  uint64_t messages_received() const;
  const std::string& topic() const;
  const std::string& profile() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace detail

/// Writes samples of the generated type `PubSubType::type` to one topic.
template <class PubSubType>
class Writer {
 public:
  using Sample = typename PubSubType::type;

  Writer(const Participant& participant, const std::string& topic,
         const WriterOptions& options = {})
      : core_(participant, topic, &detail::MakeType<PubSubType>, options) {}

  /// False when Fast DDS refused the sample (e.g. a full keep-all history past
  /// max_blocking_time); only accepted samples are counted.
  bool Write(const Sample& sample) { return core_.Write(&sample); }
  size_t matched_readers() const { return core_.matched_readers(); }
  bool WaitForReaders(size_t count, std::chrono::milliseconds timeout) const {
    return core_.WaitForReaders(count, timeout);
  }
  /// Reliable writers: true once every matched reader acknowledged every sample.
  bool WaitForAcknowledgments(std::chrono::milliseconds timeout) const {
    return core_.WaitForAcknowledgments(timeout);
  }
  uint64_t messages_sent() const { return core_.messages_sent(); }
  /// Serialized bytes handed to DDS (CDR payload including its 4-byte encapsulation header;
  /// RTPS and transport headers not included).
  uint64_t bytes_sent() const { return core_.bytes_sent(); }
  const std::string& topic() const { return core_.topic(); }
  const std::string& profile() const { return core_.profile(); }

 private:
  detail::WriterCore core_;
};

/// Reliable writers: true once every matched reader of each writer acknowledged every sample,
/// each writer waited for in turn for up to `timeout`. Components on the lockstep clock call it
/// before acknowledging a tick, so the next phase finds their samples in its readers' queues.
template <class... Writers>
bool AllAcknowledged(std::chrono::milliseconds timeout, const Writers&... writers) {
  return (writers.WaitForAcknowledgments(timeout) && ...);
}

/// Reads samples of `PubSubType::type` from one topic: pass a callback to get every sample as it
/// arrives (on a Fast DDS thread; keep it short and do not destroy the reader from it), or none
/// and call Take().
template <class PubSubType>
class Reader {
 public:
  using Sample = typename PubSubType::type;
  using Callback = std::function<void(const Sample&)>;

  Reader(const Participant& participant, const std::string& topic, Callback on_sample = {},
         const ReaderOptions& options = {})
      : on_sample_(std::move(on_sample)),
        core_(participant, topic, &detail::MakeType<PubSubType>, options,
              on_sample_ ? std::function<void()>([this] { Drain(); }) : std::function<void()>()) {}
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  std::optional<Sample> Take() {
    Sample sample;
    if (core_.TakeNext(&sample)) return sample;
    return std::nullopt;
  }
  std::vector<Sample> TakeAll() {
    std::vector<Sample> samples;
    Sample sample;
    while (core_.TakeNext(&sample)) samples.push_back(sample);
    return samples;
  }
  bool WaitForData(std::chrono::milliseconds timeout) const { return core_.WaitForData(timeout); }
  size_t matched_writers() const { return core_.matched_writers(); }
  bool WaitForWriters(size_t count, std::chrono::milliseconds timeout) const {
    return core_.WaitForWriters(count, timeout);
  }
  uint64_t messages_received() const { return core_.messages_received(); }
  const std::string& topic() const { return core_.topic(); }
  const std::string& profile() const { return core_.profile(); }

 private:
  void Drain() {
    Sample sample;
    while (core_.TakeNext(&sample)) on_sample_(sample);
  }

  Callback on_sample_;
  detail::ReaderCore core_;  // last: destroyed first, so no callback outlives on_sample_
};

}  // namespace rendezvous::dds
