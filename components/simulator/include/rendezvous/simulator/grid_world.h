// Multi-robot grid world as in the Distributed Gauss-Seidel simulations (Choudhary et al.
// IJRR 2017 Sec. 7.1): robots on lattice paths, noisy odometry, loop closures between poses
// that are lattice neighbours, inter-robot ones where two robots' regions touch.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rendezvous/interfaces/pose_graph.h"

namespace rendezvous::simulator {

struct GridWorldParams {
  uint32_t num_robots = 4;           ///< robots, each owning one block of the lattice
  uint32_t side = 5;                 ///< lattice block of each robot: side x side x side poses
  double spacing_m = 1.0;            ///< lattice spacing, metres
  double translation_sigma_m = 0.1;  ///< measurement noise, metres (per axis)
  double rotation_sigma_rad = 0.05;  ///< measurement noise, radians (per axis)
  double loop_probability = 0.3;     ///< chance that a lattice-neighbour pair gets a loop closure
  double inter_robot_probability = 0.5;  ///< same, for pairs owned by two robots
  uint64_t seed = 1;                     ///< random seed; the world is a pure function of params

  bool IsValid(std::string* why) const;
};

struct GridWorld {
  PoseGraph graph;                  ///< keys Key::Pose(robot, k), no initial estimates
  std::vector<Pose3> ground_truth;  ///< indexed like graph variables
};

/// Generates the world. Throws ConfigError naming the invalid field.
GridWorld MakeGridWorld(const GridWorldParams& params);

/// The graph of the world with `robots` blocks of side^3 poses and the other defaults.
PoseGraph GridGraph(uint32_t robots, uint32_t side, uint64_t seed);

}  // namespace rendezvous::simulator
