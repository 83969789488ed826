#include "counting_transport.h"

#include <fastdds/rtps/network/SenderResource.h>
#include <fastdds/rtps/transport/TransportReceiverInterface.h>
#include <fastrtps/utils/IPLocator.h>

#include <vector>

#include "locator_list.h"

namespace rendezvous::dds::detail {
namespace {

namespace rtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::rtps::octet;

class CountingTransport : public rtps::ChainingTransport {
 public:
  explicit CountingTransport(const CountingTransportDescriptor& d)
      : ChainingTransport(d), counter_(d.counter) {}

  // The UDP transport's own settings (whitelist, message size), as Fast DDS expects them.
  rtps::TransportDescriptorInterface* get_configuration() override {
    return low_level_transport_->get_configuration();
  }

  bool send(eprosima::fastrtps::rtps::SenderResource* low, const octet* buffer, uint32_t size,
            rtps::LocatorsIterator* begin, rtps::LocatorsIterator* end,
            const std::chrono::steady_clock::time_point& timeout) override {
    const std::vector<Locator_t> to = CopyLocators(begin, end);
    LocatorListIterator b(to.cbegin()), e(to.cend());
    const bool ok = low->send(buffer, size, &b, &e, timeout);
    if (ok) {
      for (const Locator_t& l : to) {
        if (l.kind == LOCATOR_KIND_UDPv4) counter_->Sent(IPLocator::toIPv4string(l), l.port, size);
      }
    }
    return ok;
  }

  void receive(rtps::TransportReceiverInterface* next, const octet* buffer, uint32_t size,
               const Locator_t& local, const Locator_t& remote) override {
    counter_->Received(size);
    next->OnDataReceived(buffer, size, local, remote);
  }

 private:
  std::shared_ptr<WireCounter> counter_;
};

}  // namespace

void WireCounter::Sent(const std::string& address, uint32_t port, uint32_t bytes) {
  std::lock_guard<std::mutex> lock(mutex);
  sent.bytes += bytes;
  ++sent.datagrams;
  Counts& c = sent_to[{address, port}];
  c.bytes += bytes;
  ++c.datagrams;
}

void WireCounter::Received(uint32_t bytes) {
  std::lock_guard<std::mutex> lock(mutex);
  received.bytes += bytes;
  ++received.datagrams;
}

rtps::TransportInterface* CountingTransportDescriptor::create_transport() const {
  return new CountingTransport(*this);
}

}  // namespace rendezvous::dds::detail
