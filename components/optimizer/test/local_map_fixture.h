// Two robots' local maps over one world, with true and wrong candidate edges between them.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "rendezvous/interfaces/pose_graph.h"
#include "rendezvous/interfaces/se3.h"
#include "rendezvous/optimizer/local_map_alignment.h"

namespace rendezvous::optimizer::testing {

struct LocalMapScene {
  LocalMap a, b;  ///< estimates in each robot's odometry frame
  Pose3 T_a_b;    ///< truth: B's odometry frame in A's
  std::vector<CandidateEdge> candidates;
  std::vector<bool> right;  ///< per candidate: a true edge (false: injected wrong)
};

struct LocalMapSceneOptions {
  int nodes = 20;  ///< per local map
  int right_candidates = 14;
  int wrong_candidates = 6;  ///< half wrong relative poses, half wrong node pairings
  double sigma_t_m = 0.05;   ///< candidate noise (0: exact)
  double sigma_r_rad = 0.02;
  double map_sigma_t_m = 0.0;  ///< independent error of each local-map estimate
  double map_sigma_r_rad = 0.0;
  /// Drift: each local map is dead reckoning from its first node with this odometry noise per
  /// step (0: none). Not part of the candidates' information.
  double odometry_sigma_t_m = 0.0;
  double odometry_sigma_r_rad = 0.0;
  /// With drift: the nodes carry the dead-reckoning covariance relative to the newest node
  /// (LocalMapFromGraph of the odometry graph).
  bool map_covariance = false;
  bool joint_covariance = false;  ///< with map_covariance: also LocalMap::joint_covariance
};

inline Vector6 Gaussian6(std::mt19937_64& rng, double sigma_t, double sigma_r) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vector6 v;
  for (int i = 0; i < 6; ++i) v(i) = n(rng) * (i < 3 ? sigma_t : sigma_r);
  return v;
}

// A random walk of unit steps in the plane with a little roll, pitch and height.
inline std::vector<Pose3> RandomWalk(std::mt19937_64& rng, const Pose3& start, int n) {
  std::normal_distribution<double> turn(0.0, 0.4), tilt(0.0, 0.02);
  std::vector<Pose3> out{start};
  for (int i = 1; i < n; ++i) {
    const Vector6 step =
        (Vector6() << 1.0, 0.0, tilt(rng), tilt(rng), tilt(rng), turn(rng)).finished();
    out.push_back(out.back() * se3::Exp(step));
  }
  return out;
}

inline LocalMapScene MakeLocalMapScene(uint64_t seed, const LocalMapSceneOptions& o = {}) {
  std::mt19937_64 rng(seed);
  LocalMapScene s;
  const std::vector<Pose3> world_a = RandomWalk(rng, Pose3(), o.nodes);
  const std::vector<Pose3> world_b = RandomWalk(rng, Pose3::FromPlanar(2.0, 1.0, 1.0), o.nodes);
  const Pose3 T_world_oa = Pose3::FromPlanar(-3.0, 4.0, 0.7);
  const Pose3 T_world_ob = se3::Exp((Vector6() << 12.0, -5.0, 0.3, 0.05, -0.03, 2.5).finished());
  s.T_a_b = T_world_oa.Inverse() * T_world_ob;
  for (int i = 0; i < o.nodes; ++i) {
    const Pose3 noise_a = se3::Exp(Gaussian6(rng, o.map_sigma_t_m, o.map_sigma_r_rad));
    const Pose3 noise_b = se3::Exp(Gaussian6(rng, o.map_sigma_t_m, o.map_sigma_r_rad));
    s.a.nodes.push_back({100u + i, T_world_oa.Inverse() * world_a[i] * noise_a});
    s.b.nodes.push_back({500u + i, T_world_ob.Inverse() * world_b[i] * noise_b});
  }
  if (o.odometry_sigma_t_m > 0 || o.odometry_sigma_r_rad > 0) {
    // Its own stream, so that the scenes without drift stay as they were.
    std::mt19937_64 drift_rng(seed * 7919 + 17);
    Matrix6 information = Matrix6::Zero();
    information.diagonal() << Eigen::Vector3d::Constant(
        1.0 / std::max(o.odometry_sigma_t_m * o.odometry_sigma_t_m, 1e-12)),
        Eigen::Vector3d::Constant(1.0 /
                                  std::max(o.odometry_sigma_r_rad * o.odometry_sigma_r_rad, 1e-12));
    auto drift = [&](const std::vector<Pose3>& world, uint32_t robot, LocalMap* map) {
      PoseGraph graph;
      std::vector<Key> keys;
      for (int i = 0; i < o.nodes; ++i) {
        keys.push_back(Key::Pose(robot, map->nodes[i].index));
        if (i == 0) {
          graph.AddVariable(keys[0], map->nodes[0].T_odom_node);
          continue;
        }
        RelativePoseFactor f;
        f.from = keys[i - 1];
        f.to = keys[i];
        f.T_from_to = world[i - 1].Inverse() * world[i] *
                      se3::Exp(Gaussian6(drift_rng, o.odometry_sigma_t_m, o.odometry_sigma_r_rad));
        f.information = information;
        map->nodes[i].T_odom_node = map->nodes[i - 1].T_odom_node * f.T_from_to;
        graph.AddVariable(keys[i], map->nodes[i].T_odom_node);
        graph.AddFactor(f);
      }
      if (o.map_covariance) {
        *map = LocalMapFromGraph(graph, graph.estimates(), keys, keys.back(), o.joint_covariance);
      }
    };
    drift(world_a, 0, &s.a);
    drift(world_b, 1, &s.b);
  }
  // The information covers the candidate noise and, roughly, the local maps' own error seen
  // through a lever arm of 10 m (the walks span about 20 m).
  const double st2 = o.sigma_t_m * o.sigma_t_m + 2 * o.map_sigma_t_m * o.map_sigma_t_m +
                     2 * 100.0 * o.map_sigma_r_rad * o.map_sigma_r_rad;
  const double sr2 = o.sigma_r_rad * o.sigma_r_rad + 2 * o.map_sigma_r_rad * o.map_sigma_r_rad;
  Matrix6 information = Matrix6::Zero();
  information.diagonal() << Eigen::Vector3d::Constant(1.0 / std::max(st2, 1e-4)),
      Eigen::Vector3d::Constant(1.0 / std::max(sr2, 1e-6));
  std::uniform_int_distribution<int> node(0, o.nodes - 1);
  auto truth = [&](int i, int j) { return world_a[i].Inverse() * world_b[j]; };
  auto add = [&](int i, int j, const Pose3& z, bool right) {
    s.candidates.push_back({s.a.nodes[i].index, s.b.nodes[j].index, z, information});
    s.right.push_back(right);
  };
  for (int k = 0; k < o.right_candidates; ++k) {
    const int i = node(rng), j = node(rng);
    add(i, j, truth(i, j) * se3::Exp(Gaussian6(rng, o.sigma_t_m, o.sigma_r_rad)), true);
  }
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < o.wrong_candidates; ++k) {
    const int i = node(rng), j = node(rng);
    if (k % 2 == 0) {
      // A wrong relative pose: anywhere within 8 m, any heading.
      add(i, j,
          se3::Exp((Vector6() << 8 * u(rng), 8 * u(rng), 0.5 * u(rng), 0.1 * u(rng), 0.1 * u(rng),
                    M_PI * u(rng))
                       .finished()),
          false);
    } else {
      // The right measurement of (i, j) attached to another node of B.
      int wrong_j = node(rng);
      while (wrong_j == j) wrong_j = node(rng);
      add(i, wrong_j, truth(i, j) * se3::Exp(Gaussian6(rng, o.sigma_t_m, o.sigma_r_rad)), false);
    }
  }
  // Shuffle, so that the wrong candidates are not the last ones.
  std::vector<size_t> order(s.candidates.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::shuffle(order.begin(), order.end(), rng);
  LocalMapScene shuffled = s;
  for (size_t k = 0; k < order.size(); ++k) {
    shuffled.candidates[k] = s.candidates[order[k]];
    shuffled.right[k] = s.right[order[k]];
  }
  return shuffled;
}

}  // namespace rendezvous::optimizer::testing
