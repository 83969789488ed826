// The radio channel between robots, without DDS: which pairs can talk at a clock time, from a
// range model on the robots' true positions (given to the radio alone by the experiment: they
// are the channel, never the robots' knowledge) or from a per-pair schedule (recorded data);
// and each link's transmission queue, which delivers a sample once its bytes have crossed the
// link at the link's rate, on the clock.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace rendezvous::radio {

/// One robot's true position over time, piecewise linear between samples (held before the
/// first and after the last).
struct PositionTrack {
  std::vector<double> t_s;                ///< increasing
  std::vector<Eigen::Vector3d> position;  ///< world frame, metres
  Eigen::Vector3d At(double t) const;
};

/// A scheduled link: robots a and b can talk during [start_s, end_s).
struct ScheduledLink {
  uint32_t robot_a = 0, robot_b = 0;
  double start_s = 0.0, end_s = 0.0;
};

class Channel {
 public:
  /// Reads a channel file (JSON): {"range_m": R, "tracks": [{"robot": r, "t_s": [...],
  /// "position": [[x, y, z], ...]}, ...]} for the range model, or {"links": [{"robots": [a, b],
  /// "start_s": s, "end_s": e}, ...]} for a schedule. `range_m` > 0 overrides the file's.
  /// Throws IoError / ConfigError naming the file and field.
  static Channel FromFile(const std::string& path, double range_m = 0.0);
  static Channel FromTracks(std::map<uint32_t, PositionTrack> tracks, double range_m);
  static Channel FromSchedule(std::vector<ScheduledLink> links);

  /// Whether robots a and b can talk at clock time t.
  bool Up(uint32_t a, uint32_t b, double t) const;
  double range_m() const { return range_m_; }

 private:
  std::map<uint32_t, PositionTrack> tracks_;
  std::vector<ScheduledLink> schedule_;
  double range_m_ = 0.0;
};

/// Writes the range-model channel file that Channel::FromFile reads.
void WriteChannelFile(const std::map<uint32_t, PositionTrack>& tracks, double range_m,
                      const std::string& path);

/// One direction of one link, for one kind of sample: samples wait in FIFO order and each leaves
/// once its bytes have been transmitted at `bytes_per_second` after the previous one (0: at
/// once). Queues of several kinds on the same link share its transmitter: pass them the same
/// `link_free_at` (the clock time the link finishes what it has been given).
template <class Sample>
class LinkQueue {
 public:
  struct Item {
    Sample sample;
    uint64_t bytes = 0;
    double done_s = 0.0;  ///< clock time the last byte has crossed
  };

  explicit LinkQueue(double bytes_per_second = 0.0,
                     std::shared_ptr<double> link_free_at = std::make_shared<double>(0.0))
      : rate_(bytes_per_second), free_at_(std::move(link_free_at)) {}
  /// Queues a sample handed over at clock time t.
  void Push(Sample s, uint64_t bytes, double t) {
    const double start = std::max(t, *free_at_);
    *free_at_ = start + (rate_ > 0 ? static_cast<double>(bytes) / rate_ : 0.0);
    items_.push_back({std::move(s), bytes, *free_at_});
  }
  /// Samples fully transmitted by clock time t, in order.
  std::vector<Item> Ready(double t) {
    std::vector<Item> out;
    while (!items_.empty() && items_.front().done_s <= t + 1e-9) {
      out.push_back(std::move(items_.front()));
      items_.pop_front();
    }
    return out;
  }
  /// The link went down at t: everything queued is lost; returns how many samples.
  size_t Drop(double t) {
    const size_t n = items_.size();
    items_.clear();
    *free_at_ = std::min(*free_at_, t);
    return n;
  }
  size_t size() const { return items_.size(); }

 private:
  double rate_ = 0.0;
  std::shared_ptr<double> free_at_;
  std::deque<Item> items_;
};

}  // namespace rendezvous::radio
