// The object mapper component: takes one robot's camera (rt/rendezvous/camera_info), keyframes,
// depth clouds and detections from the robot's own DDS domain (published by the sim_frontend
// component, or any front-end; keyframes wait until a valid camera arrived), turns detections
// into pose-object factors by aligning the class models of the object catalogue (param
// `catalogue`: catalogue.yaml or its folder, objects::ReadCatalogue) with objects_core, keeps
// the robot's landmark map, and during rendezvous exchanges object lists (never point clouds)
// over the radio; the lower id of each pair aligns the two lists and sends the resulting
// inter-robot constraints to the other.
// With each graph (rt/rendezvous/local_graph) it writes its own objects
// (rt/rendezvous/own_objects, robot domain only) for the map export.
// At the end of the mission it writes graph.g2o (own graph plus inter-robot constraints),
// objects.json and mission.json into its output folder.
#pragma once

#include <memory>

#include "rendezvous/interfaces/component.h"

namespace rendezvous::object_slam {

class MapperComponent : public Component {
 public:
  explicit MapperComponent(const ComponentOptions& options);
  ~MapperComponent() override;
  void Spin() override;
  bool Done() const override;
  std::string Status() const override;
  void Shutdown() override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rendezvous::object_slam
