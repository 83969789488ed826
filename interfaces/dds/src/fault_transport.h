// Internal: a Fast DDS ChainingTransport over UDPv4 that injects faults into every datagram
// the participant sends (WireFaults: loss, duplication, reordering, delay). Faults act on the
// send side only, so every receiver sees them and nothing the transport holds outlives a call
// into it except one reordered datagram's bytes and destinations.
#pragma once

#include <fastdds/rtps/transport/ChainingTransport.h>
#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>

#include <memory>
#include <mutex>
#include <random>
#include <utility>

#include "rendezvous/interfaces/wire_faults.h"

namespace rendezvous::dds::detail {

struct FaultState {
  explicit FaultState(const WireFaults& f) : faults(f), rng(f.seed) {}
  const WireFaults faults;
  std::mutex mutex;
  std::mt19937_64 rng;
  WireFaultCounts counts;

  WireFaultCounts Counts() {
    std::lock_guard<std::mutex> lock(mutex);
    return counts;
  }
};

class FaultTransportDescriptor : public eprosima::fastdds::rtps::ChainingTransportDescriptor {
 public:
  FaultTransportDescriptor(
      std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> low_level,
      std::shared_ptr<FaultState> state)
      : ChainingTransportDescriptor(std::move(low_level)), state(std::move(state)) {}
  eprosima::fastdds::rtps::TransportInterface* create_transport() const override;

  std::shared_ptr<FaultState> state;
};

}  // namespace rendezvous::dds::detail
