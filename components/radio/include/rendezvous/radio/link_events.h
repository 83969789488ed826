// A robot's radio links as its mapping components see them: the mission_radio's link events
// (rt/rendezvous/link_status) give who is in range now; a peer that comes (back) into range has
// not been told what the robot shares until the component says so; every event is logged for
// mission.json (`link_events`). DDS-free: the components hand in each LinkStatus_'s fields.
#pragma once

#include <cstdint>
#include <set>

#include "rendezvous/interfaces/json.h"

namespace rendezvous::radio {

class LinkEvents {
 public:
  explicit LinkEvents(uint32_t robot);

  /// One event of the radio of `robot` about `peer` at stamp_ns. Returns false, changing
  /// nothing, for an event of another robot's radio or about the robot itself.
  bool Apply(uint32_t robot, uint32_t peer, bool up, uint64_t stamp_ns);

  const std::set<uint32_t>& in_range() const { return in_range_; }
  bool AnyInRange() const { return !in_range_.empty(); }
  /// A peer in range that has not been told since it came into range.
  bool SomeoneNew() const;
  /// Every peer in range has been told.
  void ToldAll();
  /// [{"t_s", "peer", "up"}, ...] in arrival order.
  const Json& log() const;

 private:
  uint32_t robot_;
  std::set<uint32_t> in_range_, told_;
  Json log_;
};

}  // namespace rendezvous::radio
