// Internal: destinations copied out of Fast DDS's one-pass LocatorsIterator, so a chaining
// transport can look at them and still hand the same list to the transport below.
#pragma once

#include <fastdds/rtps/common/Locator.h>

#include <fastdds/rtps/common/LocatorsIterator.hpp>
#include <vector>

namespace rendezvous::dds::detail {

class LocatorListIterator : public eprosima::fastdds::rtps::LocatorsIterator {
 public:
  using Locator = eprosima::fastrtps::rtps::Locator_t;
  explicit LocatorListIterator(std::vector<Locator>::const_iterator it) : it_(it) {}
  LocatorsIterator& operator++() override {
    ++it_;
    return *this;
  }
  bool operator==(const LocatorsIterator& other) const override {
    return it_ == static_cast<const LocatorListIterator&>(other).it_;
  }
  bool operator!=(const LocatorsIterator& other) const override { return !(*this == other); }
  const eprosima::fastdds::rtps::Locator& operator*() const override { return *it_; }

 private:
  std::vector<Locator>::const_iterator it_;
};

/// Walks [begin, end) once into a vector.
inline std::vector<eprosima::fastrtps::rtps::Locator_t> CopyLocators(
    eprosima::fastdds::rtps::LocatorsIterator* begin,
    eprosima::fastdds::rtps::LocatorsIterator* end) {
  std::vector<eprosima::fastrtps::rtps::Locator_t> out;
  for (; *begin != *end; ++*begin) out.push_back(**begin);
  return out;
}

}  // namespace rendezvous::dds::detail
