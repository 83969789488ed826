#include "fault_transport.h"

#include <fastdds/rtps/network/SenderResource.h>
#include <fastdds/rtps/transport/TransportReceiverInterface.h>

#include <chrono>
#include <optional>
#include <thread>
#include <vector>

#include "locator_list.h"

namespace rendezvous::dds::detail {
namespace {

namespace rtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::rtps::octet;

struct Datagram {
  std::vector<octet> bytes;
  std::vector<Locator_t> to;
};

class FaultTransport : public rtps::ChainingTransport {
 public:
  explicit FaultTransport(const FaultTransportDescriptor& d)
      : ChainingTransport(d), state_(d.state) {}

  rtps::TransportDescriptorInterface* get_configuration() override {
    return low_level_transport_->get_configuration();
  }

  bool send(eprosima::fastrtps::rtps::SenderResource* low, const octet* buffer, uint32_t size,
            rtps::LocatorsIterator* begin, rtps::LocatorsIterator* end,
            const std::chrono::steady_clock::time_point& timeout) override {
    Datagram now{std::vector<octet>(buffer, buffer + size), CopyLocators(begin, end)};
    const WireFaults& f = state_->faults;
    bool drop = false, twice = false;
    std::optional<Datagram> held_out;
    {
      std::lock_guard<std::mutex> lock(state_->mutex);
      WireFaultCounts& c = state_->counts;
      ++c.datagrams;
      // Three draws per datagram whatever the outcome, so each fault's stream is fixed by the
      // seed and the datagram's position.
      const double u_loss = unit_(state_->rng), u_dup = unit_(state_->rng),
                   u_hold = unit_(state_->rng);
      if (f.delay_ms > 0) ++c.delayed;
      drop = u_loss < f.loss;
      if (drop) {
        ++c.dropped;
        return true;  // lost in the air: the sender cannot tell
      }
      if (!held_ && u_hold < f.reorder) {
        ++c.reordered;
        held_ = std::move(now);
        return true;  // leaves after the next datagram
      }
      twice = u_dup < f.duplicate;
      if (twice) ++c.duplicated;
      if (held_) {
        held_out = std::move(held_);
        held_.reset();
      }
    }
    if (f.delay_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(f.delay_ms));
    bool ok = Forward(low, now, timeout);
    if (twice) Forward(low, now, timeout);
    if (held_out) Forward(low, *held_out, timeout);
    return ok;
  }

  void receive(rtps::TransportReceiverInterface* next, const octet* buffer, uint32_t size,
               const Locator_t& local, const Locator_t& remote) override {
    next->OnDataReceived(buffer, size, local, remote);
  }

 private:
  static bool Forward(eprosima::fastrtps::rtps::SenderResource* low, const Datagram& d,
                      const std::chrono::steady_clock::time_point& timeout) {
    LocatorListIterator b(d.to.cbegin()), e(d.to.cend());
    return low->send(d.bytes.data(), static_cast<uint32_t>(d.bytes.size()), &b, &e, timeout);
  }

  std::shared_ptr<FaultState> state_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  std::optional<Datagram> held_;  // guarded by state_->mutex
};

}  // namespace

rtps::TransportInterface* FaultTransportDescriptor::create_transport() const {
  return new FaultTransport(*this);
}

}  // namespace rendezvous::dds::detail
