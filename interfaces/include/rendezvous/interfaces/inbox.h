// What a component's DDS callbacks hand its Spin(): samples pushed from any thread (waking the
// component), taken on the component's own thread, all at once or those a predicate selects.
#pragma once

#include <deque>
#include <functional>
#include <mutex>
#include <utility>

namespace rendezvous {

template <class T>
class Inbox {
 public:
  /// `wake` (may be empty) is called after every push: ComponentOptions::wake.
  explicit Inbox(std::function<void()> wake = {}) : wake_(std::move(wake)) {}

  void Push(const T& sample) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.push_back(sample);
    }
    if (wake_) wake_();
  }

  /// Everything pushed so far, oldest first.
  std::deque<T> Take() {
    std::deque<T> out;
    std::lock_guard<std::mutex> lock(mutex_);
    out.swap(queue_);
    return out;
  }

  /// The samples for which `take(sample)` holds, oldest first; the others stay, in order.
  template <class Predicate>
  std::deque<T> TakeIf(Predicate take) {
    std::deque<T> out, keep;
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& s : queue_) (take(s) ? out : keep).push_back(std::move(s));
    queue_.swap(keep);
    return out;
  }

 private:
  std::mutex mutex_;
  std::deque<T> queue_;
  std::function<void()> wake_;
};

}  // namespace rendezvous
