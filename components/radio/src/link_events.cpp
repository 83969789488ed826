// A robot's radio links as its components see them (see link_events.h).
#include "rendezvous/radio/link_events.h"

#include <nlohmann/json.hpp>

namespace rendezvous::radio {

LinkEvents::LinkEvents(uint32_t robot) : robot_(robot), log_(Json::array()) {}

bool LinkEvents::Apply(uint32_t robot, uint32_t peer, bool up, uint64_t stamp_ns) {
  if (robot != robot_ || peer == robot_) return false;
  if (up) {
    in_range_.insert(peer);
    told_.erase(peer);  // a new meeting: tell it again
  } else {
    in_range_.erase(peer);
  }
  log_.push_back(Json{{"t_s", static_cast<double>(stamp_ns) * 1e-9}, {"peer", peer}, {"up", up}});
  return true;
}

bool LinkEvents::SomeoneNew() const {
  for (uint32_t p : in_range_)
    if (!told_.count(p)) return true;
  return false;
}

void LinkEvents::ToldAll() { told_.insert(in_range_.begin(), in_range_.end()); }

const Json& LinkEvents::log() const { return log_; }

}  // namespace rendezvous::radio
