// Internal: a Fast DDS ChainingTransport over UDPv4 that counts every datagram sent and
// received (RTPS headers, discovery, heartbeats, acknacks and resends included), per
// destination locator. Bytes are UDP payloads (the RTPS message); IP and UDP headers (28 bytes
// per datagram on IPv4) are not included: add datagrams x 28 for them.
#pragma once

#include <fastdds/rtps/transport/ChainingTransport.h>
#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

namespace rendezvous::dds::detail {

struct WireCounter {
  struct Counts {
    uint64_t bytes = 0;
    uint64_t datagrams = 0;
  };
  std::mutex mutex;
  Counts sent, received;
  std::map<std::pair<std::string, uint32_t>, Counts> sent_to;  // (address, port)
  std::map<std::pair<std::string, uint32_t>, std::string>
      listener_of;  // discovered participants' locators

  void Sent(const std::string& address, uint32_t port, uint32_t bytes);
  void Received(uint32_t bytes);
};

class CountingTransportDescriptor : public eprosima::fastdds::rtps::ChainingTransportDescriptor {
 public:
  CountingTransportDescriptor(
      std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> low_level,
      std::shared_ptr<WireCounter> counter)
      : ChainingTransportDescriptor(std::move(low_level)), counter(std::move(counter)) {}
  eprosima::fastdds::rtps::TransportInterface* create_transport() const override;

  std::shared_ptr<WireCounter> counter;
};

}  // namespace rendezvous::dds::detail
