#include "rendezvous/association/synthetic_scene.h"

#include <cmath>
#include <random>

#include "rendezvous/interfaces/assignment.h"

namespace rendezvous::association::synthetic {
namespace {

// Camera looking left of the robot (at the circle's centre): optical z = robot y, image x =
// robot x, image down = robot -z; 0.5 m above the robot frame.
Pose3 CameraMount() {
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(1, 0, 0);
  R.col(1) = Eigen::Vector3d(0, 0, -1);
  R.col(2) = Eigen::Vector3d(0, 1, 0);
  return Pose3(R, Eigen::Vector3d(0, 0, 0.5));
}

}  // namespace

Scene MakeScene(const SceneParams& p) {
  std::mt19937 rng(p.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Scene scene;
  scene.camera = CameraInfo::Pinhole(640, 480, 500, 500, 320, 240, CameraMount());
  scene.model = DetectorModel::Uniform(p.num_classes, p.class_correct);
  auto random_in_cluster = [&]() {
    const double r = p.cluster_radius_m * std::sqrt(uniform(rng));
    const double a = 2 * M_PI * uniform(rng);
    return Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0.3 + 0.4 * uniform(rng));
  };
  for (int i = 0; i < p.pairs; ++i) {
    const Eigen::Vector3d c = random_in_cluster();
    const double a = 2 * M_PI * uniform(rng);
    const Eigen::Vector3d half(0.5 * p.pair_separation_m * std::cos(a),
                               0.5 * p.pair_separation_m * std::sin(a), 0.0);
    const int cls = i % p.num_classes;
    scene.objects.push_back({c + half, cls});
    scene.objects.push_back({c - half, cls});
  }
  for (int i = 0; i < p.singles; ++i) {
    scene.objects.push_back({random_in_cluster(), (p.pairs + i) % p.num_classes});
  }
  const double st = p.odometry_sigma_t_m, sr = p.odometry_sigma_r_rad;
  const double small_t = 1e-3, small_r = 1e-3;  // out-of-plane noise of a planar robot
  Vector6 sigma;
  sigma << st, st, small_t, small_r, small_r, sr;
  const Matrix6 information = sigma.array().square().inverse().matrix().asDiagonal();
  std::poisson_distribution<int> false_count(p.false_positives);
  std::uniform_int_distribution<int> any_class(0, p.num_classes - 1);
  const CameraInfo& cam = scene.camera;
  for (int t = 0; t < p.keyframes; ++t) {
    Keyframe kf;
    const double theta = 2 * M_PI * t / p.keyframes;
    kf.T_world_robot = Pose3::FromPlanar(p.circle_radius_m * std::cos(theta),
                                         p.circle_radius_m * std::sin(theta), theta + M_PI / 2);
    if (t > 0) {
      const Pose3 truth = scene.keyframes.back().T_world_robot.Inverse() * kf.T_world_robot;
      Vector6 noise;
      for (int i = 0; i < 6; ++i) noise[i] = sigma[i] * gauss(rng);
      kf.T_prev_this = truth * se3::Exp(noise);
    }
    kf.information = information;
    const Pose3 T_world_camera = kf.T_world_robot * cam.T_robot_camera;
    for (size_t o = 0; o < scene.objects.size(); ++o) {
      const Eigen::Vector3d p_c = T_world_camera.Inverse() * scene.objects[o].position;
      if (p_c.z() < 0.5) continue;
      const Eigen::Vector2d uv = cam.Project(p_c);
      if (!cam.InImage(uv) || uniform(rng) > p.detection_probability) continue;
      Detection d;
      const double side = cam.fx() * p.object_size_m / p_c.z();
      d.box_size_px = Eigen::Vector2d(side, side) * (1 + 0.05 * gauss(rng));
      d.box_size_px = d.box_size_px.cwiseMax(2.0);
      d.z = uv + p.box_sigma_fraction * side * Eigen::Vector2d(gauss(rng), gauss(rng));
      const int cls = scene.objects[o].class_id;
      if (p.num_classes > 1 && uniform(rng) > p.class_correct) {
        d.class_id =
            (cls + 1 + static_cast<int>(uniform(rng) * (p.num_classes - 1))) % p.num_classes;
        d.score = 0.2 + 0.5 * uniform(rng);
      } else {
        d.class_id = cls;
        d.score = 0.5 + 0.5 * uniform(rng);
      }
      d.depth_m = p_c.z() * std::max(0.2, 1 + p.depth_sigma_fraction * gauss(rng));
      kf.detections.push_back(d);
      kf.truth.push_back(static_cast<int>(o));
    }
    for (int f = false_count(rng); f > 0; --f) {
      Detection d;
      d.z = Eigen::Vector2d(cam.width * uniform(rng), cam.height * uniform(rng));
      const double side = 20 + 40 * uniform(rng);
      d.box_size_px = Eigen::Vector2d(side, side);
      d.class_id = any_class(rng);
      d.score = 0.1 + 0.5 * uniform(rng);
      d.depth_m = 2 + 10 * uniform(rng);
      kf.detections.push_back(d);
      kf.truth.push_back(-1);
    }
    scene.keyframes.push_back(std::move(kf));
  }
  return scene;
}

SemanticSlamResults RunScene(const Scene& scene, const SemanticSlamParams& params, int solve_every,
                             size_t window) {
  SemanticSlam slam(scene.camera, scene.model, params, scene.keyframes.front().T_world_robot);
  for (size_t t = 0; t < scene.keyframes.size(); ++t) {
    const Keyframe& kf = scene.keyframes[t];
    slam.AddKeyframe(kf.T_prev_this, kf.information, kf.detections);
    if (solve_every > 0 && (t + 1) % solve_every == 0) slam.Solve(window);
  }
  return slam.Solve();
}

Metrics Evaluate(const Scene& scene, const SemanticSlamResults& results, int min_detections,
                 double max_match_m) {
  Metrics m;
  m.true_landmarks = static_cast<int>(scene.objects.size());
  std::vector<int> kept;
  for (size_t j = 0; j < results.landmarks.size(); ++j) {
    if (results.landmarks[j].detections >= min_detections) kept.push_back(static_cast<int>(j));
  }
  m.estimated_landmarks = static_cast<int>(kept.size());
  m.landmark_count_error = std::abs(m.estimated_landmarks - m.true_landmarks);
  Eigen::MatrixXd cost(kept.size(), scene.objects.size());
  for (size_t i = 0; i < kept.size(); ++i) {
    for (size_t o = 0; o < scene.objects.size(); ++o) {
      cost(i, o) = (results.landmarks[kept[i]].position - scene.objects[o].position).norm();
    }
  }
  AssignmentParams ap;
  ap.max_cost = max_match_m;
  const Assignment as = SolveAssignment(cost, ap);
  std::vector<int> object_of(results.landmarks.size(), -1);
  double sq = 0.0;
  for (const auto& [i, o] : as.pairs) {
    object_of[kept[i]] = o;
    sq += cost(i, o) * cost(i, o);
  }
  m.matched = static_cast<int>(as.pairs.size());
  m.position_rmse_m = m.matched > 0 ? std::sqrt(sq / m.matched) : 0.0;
  double ate = 0.0;
  int true_total = 0, true_right = 0, true_clutter = 0, false_total = 0, false_rejected = 0;
  for (size_t t = 0; t < scene.keyframes.size(); ++t) {
    const Keyframe& kf = scene.keyframes[t];
    ate += (results.poses[t].t - kf.T_world_robot.t).squaredNorm();
    for (size_t k = 0; k < kf.truth.size(); ++k) {
      const int est = results.most_likely[t][k];
      const int obj = est >= 0 ? object_of[est] : -1;
      if (kf.truth[k] >= 0) {
        ++true_total;
        true_right += obj == kf.truth[k];
        true_clutter += est < 0;
      } else {
        ++false_total;
        false_rejected += obj < 0;
      }
    }
  }
  m.ate_m = std::sqrt(ate / scene.keyframes.size());
  m.association_accuracy = true_total > 0 ? static_cast<double>(true_right) / true_total : 1.0;
  m.true_as_clutter = true_total > 0 ? static_cast<double>(true_clutter) / true_total : 0.0;
  m.false_positive_rejection =
      false_total > 0 ? static_cast<double>(false_rejected) / false_total : 1.0;
  return m;
}

}  // namespace rendezvous::association::synthetic
