// Test fixture: landmark maps built from a simulated world's ground-truth object poses with
// noise (no point clouds), so the mapping and alignment logic is tested on its own.
#pragma once

#include <map>
#include <random>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/object_slam/landmark_mapper.h"
#include "rendezvous/object_slam/map_alignment.h"
#include "rendezvous/simulator/object_world.h"

namespace rendezvous::object_slam::testing {

inline std::vector<ObjectClassInfo> ClassInfos(const simulator::ObjectWorld& w) {
  std::vector<ObjectClassInfo> out;
  for (const auto& c : w.classes)
    out.push_back({c.name, c.extent, DetectYawSymmetry(c.model_points, 0.01)});
  return out;
}

inline const simulator::ObjectWorld& World() {
  static const simulator::ObjectWorld w = [] {
    simulator::ObjectWorldParams p;
    p.seed = 3;
    return simulator::MakeObjectWorld(p);
  }();
  return w;
}

/// Builds robot r's map from its noisy odometry and ground-truth object poses with noise; each
/// measurement of a symmetric class gets a random element of its group, as a model aligner
/// would return. `truth_of` maps landmark index -> object id (majority).
inline LandmarkMapper BuildMap(const simulator::ObjectWorld& w, size_t r, uint64_t seed,
                               std::map<uint64_t, int64_t>* truth_of = nullptr) {
  const auto classes = ClassInfos(w);
  LandmarkMapper m(static_cast<uint32_t>(r), classes);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const auto& run = w.robots[r];
  std::map<uint64_t, std::map<int64_t, int>> votes;
  for (size_t k = 0; k < run.keyframes.size(); ++k) {
    m.AddKeyframe(k, run.keyframes[k].T_prev_this, run.keyframes[k].information);
    if (k % 20 == 19) m.Optimize();  // as the mapper component does
    for (const auto& d : run.keyframes[k].detections) {
      if (d.object_id < 0) continue;
      const auto& obj = w.objects[d.object_id];
      Pose3 T = run.T_world_robot[k].Inverse() * obj.T_world_object;
      Vector6 xi;
      xi << 0.02 * n(rng), 0.02 * n(rng), 0.01 * n(rng), 0.01 * n(rng), 0.01 * n(rng),
          0.03 * n(rng);
      T = T * se3::Exp(xi);
      const YawSymmetry& s = classes[obj.class_id].symmetry;
      const double step = s.continuous()
                              ? 2.0 * M_PI * std::uniform_real_distribution<>(0, 1)(rng)
                              : 2.0 * M_PI * static_cast<double>(rng() % s.order) / s.order;
      T.R = T.R * Rz(step);
      ObjectObservation o;
      o.keyframe = k;
      o.class_id = obj.class_id;
      o.T_robot_object = T;
      o.information = Matrix6::Identity() * 400.0;
      const uint64_t l = m.AddObservation(o);
      ++votes[l][d.object_id];
    }
  }
  m.Optimize();
  if (truth_of) {
    for (const auto& [l, v] : votes) {
      int best = 0;
      for (const auto& [id, c] : v) {
        if (c > best) {
          best = c;
          (*truth_of)[l] = id;
        }
      }
    }
  }
  return m;
}

inline std::vector<SharedObject> Shared(const LandmarkMapper& m) {
  std::vector<SharedObject> out;
  for (const auto& l : m.ConfirmedLandmarks()) {
    out.push_back(
        {l.index, l.class_id, l.T_odom_object, l.covariance, m.classes()[l.class_id].extent});
  }
  return out;
}

}  // namespace rendezvous::object_slam::testing
