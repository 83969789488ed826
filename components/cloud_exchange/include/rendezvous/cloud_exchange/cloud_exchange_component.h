// The `cloud_exchange` component: the point-cloud baseline of the object exchange
// (objects.exchange: point_clouds). It reads its robot's keyframes (rt/rendezvous/keyframes:
// T_odom_keyframe), depth clouds (rt/rendezvous/point_cloud), camera extrinsics
// (rt/rendezvous/camera_info) and link events (rt/rendezvous/link_status) on the robot's
// domain; when a link comes up it sends the robot's voxel-filtered map to that peer as
// CloudChunk_s (rt/rendezvous/cloud_chunk, at most 1400 bytes each) through the mission_radio,
// paced at the link's rate (CloudSender), and reassembles what the peers send (CloudReceiver).
// Acts in the clock's map phase. Writes cloud_exchange.json: per peer what was sent, and per
// sender what arrived and when the transfer completed.
#pragma once

#include <memory>

#include "rendezvous/interfaces/component.h"

namespace rendezvous::cloud_exchange {

/// YAML section `cloud_exchange`: voxel_m (0.05 m), horizon_s (0.25 s: the clock step),
/// expect_readers (1: the radio), see ExchangeParams. The camera's extrinsics come from the
/// front-end's rt/rendezvous/camera_info; clouds wait for one.
class CloudExchangeComponent : public Component {
 public:
  explicit CloudExchangeComponent(const ComponentOptions& options);
  ~CloudExchangeComponent() override;
  void Spin() override;
  bool Done() const override;
  std::string Status() const override;
  void Shutdown() override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rendezvous::cloud_exchange
