// The `mission_radio` component: one robot's radio during the mission, on the lockstep clock.
// It is the robot's only source of "we met": at every tick it asks the channel (range model on
// the true positions, or a schedule) which links are up and publishes each change on the robot's
// domain (rt/rendezvous/link_status). What the robot's mapper writes for other robots (object
// lists to every robot in range, loop closures to one) goes through one transmission queue per
// link at `bytes_per_second` on the clock, to the peer's radio on the team domain (one
// partition per receiving robot), which hands it to its robot. With `cloud_chunks` it carries
// the point-cloud baseline's chunks (rt/rendezvous/cloud_chunk, each to its addressee) the same
// way; with `object_models` the model matcher's shared models and keyframe views
// (rt/rendezvous/shared_object_models, rt/rendezvous/shared_object_views, to every robot in
// range). The team-domain participant runs on UDPv4 alone and counts its datagrams (RTPS headers,
// discovery, heartbeats, acknacks, resends). Writes radio_links.json (per link: the bytes that
// crossed, by topic, and the wire bytes to the peer's radio) and link_events.json.
#pragma once

#include <memory>
#include <string>

#include "rendezvous/interfaces/component.h"
#include "rendezvous/interfaces/wire_faults.h"

namespace rendezvous::radio {

/// The `mission_radio` YAML section.
struct MissionRadioParams {
  uint32_t team_domain = 100;     ///< DDS domain shared by the team's radios
  std::string session;            ///< partition prefix that isolates one experiment
  std::vector<uint32_t> team;     ///< every robot id
  double bytes_per_second = 0.0;  ///< per link and direction, on the clock; 0 = unlimited
  double loss = 0.0;              ///< probability that a sample is lost on a link, [0, 1)
  uint64_t seed = 1;              ///< loss randomness
  std::string channel;            ///< channel file (radio::Channel::FromFile), required
  double range_m = 0.0;           ///< > 0: overrides the channel file's range
  int expect_readers = 1;         ///< robot-domain readers (the mapper) to match before starting
  int expect_optimizer = 0;  ///< robot-domain team optimizers (0 or 1) to match before starting
  bool cloud_chunks =
      false;  ///< also carry rt/rendezvous/cloud_chunk (objects.exchange: point_clouds)
  /// Also carry the model_matcher's shared object models and keyframe views.
  bool object_models = false;
  /// Also carry rt/rendezvous/local_map to every robot in range (objects.exchange: local_maps).
  bool local_maps = false;
  /// Faults on every datagram of the team-domain participant (section `wire_faults`); the
  /// reliable protocol repairs them, unlike `loss`, which drops whole samples.
  WireFaults wire_faults;

  bool IsValid(std::string* why) const;
  static MissionRadioParams FromParams(const ParamNode& node);
};

}  // namespace rendezvous::radio
