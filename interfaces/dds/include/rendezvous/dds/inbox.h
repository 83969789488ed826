// Samples a DDS listener thread hands to a component's spin thread: pushed under the
// component's mutex (then the component is woken), taken all at once.
#pragma once

#include <deque>
#include <functional>
#include <mutex>

namespace rendezvous::dds {

template <class Sample>
struct Inbox {
  std::deque<Sample> samples;

  void Push(std::mutex* m, const Sample& s, const std::function<void()>& wake) {
    {
      std::lock_guard<std::mutex> lock(*m);
      samples.push_back(s);
    }
    if (wake) wake();
  }
  std::deque<Sample> Take(std::mutex* m) {
    std::lock_guard<std::mutex> lock(*m);
    std::deque<Sample> out;
    out.swap(samples);
    return out;
  }
};

}  // namespace rendezvous::dds
