#include "rendezvous/association/semantic_slam.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "rendezvous/association/synthetic_scene.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::association {
namespace {

TEST(SemanticSlamParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(SemanticSlamParams{}.IsValid(&why)) << why;
}

TEST(SemanticSlamParams, FromParamsNamesBadFields) {
  const SemanticSlamParams p = SemanticSlamParams::FromParams(ParamNode::Parse(
      "method: hard\nmax_em_iterations: 5\nmin_landmark_support: 1\ne_step: {max_exact_size: 8}"));
  EXPECT_DOUBLE_EQ(p.min_landmark_support, 1.0);
  EXPECT_EQ(p.method, Method::kHard);
  EXPECT_EQ(p.max_em_iterations, 5);
  EXPECT_EQ(p.e_step.max_exact_size, 8);
  try {
    SemanticSlamParams::FromParams(ParamNode::Parse("method: soft"));
    FAIL() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("method"), std::string::npos) << e.what();
  }
  try {
    SemanticSlamParams::FromParams(ParamNode::Parse("box_sigma_fraction: 0"));
    FAIL() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("box_sigma_fraction"), std::string::npos) << e.what();
  }
  EXPECT_THROW(SemanticSlamParams::FromParams(ParamNode::Parse("e_step: {max_exact_size: 0}")),
               ConfigError);
  try {
    SemanticSlamParams::FromParams(ParamNode::Parse("depth_gate_chi2: -1"));
    FAIL() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("depth_gate_chi2"), std::string::npos) << e.what();
  }
  EXPECT_EQ(MethodFromString("em"), Method::kEm);
  EXPECT_EQ(ToString(Method::kHard), "hard");
}

TEST(SemanticSlam, CleanSceneRecoversEveryObject) {
  synthetic::SceneParams sp;
  sp.false_positives = 0.0;
  sp.class_correct = 1.0;
  sp.detection_probability = 1.0;
  sp.odometry_sigma_t_m = 0.01;
  sp.odometry_sigma_r_rad = 0.002;
  sp.pairs = 0;
  sp.singles = 4;
  const synthetic::Scene scene = synthetic::MakeScene(sp);
  for (Method method : {Method::kEm, Method::kHard}) {
    SemanticSlamParams params;
    params.method = method;
    const SemanticSlamResults r = synthetic::RunScene(scene, params);
    const synthetic::Metrics m = synthetic::Evaluate(scene, r);
    EXPECT_EQ(m.estimated_landmarks, 4) << ToString(method);
    EXPECT_EQ(m.matched, 4) << ToString(method);
    EXPECT_LT(m.position_rmse_m, 0.15) << ToString(method);
    EXPECT_GT(m.association_accuracy, 0.95) << ToString(method);
    for (const auto& l : r.landmarks) EXPECT_EQ(l.class_posterior.size(), 3);
  }
}

// The best landmark of a detection is its most likely association whenever that is a landmark,
// and its weight is in [0, 1].
TEST(SemanticSlam, BestLandmarkAgreesWithMostLikely) {
  const synthetic::Scene scene = synthetic::MakeScene({});
  const SemanticSlamResults r = synthetic::RunScene(scene, SemanticSlamParams());
  ASSERT_EQ(r.best_landmark.size(), r.most_likely.size());
  size_t clutter_with_landmark = 0;
  for (size_t t = 0; t < r.most_likely.size(); ++t) {
    ASSERT_EQ(r.best_landmark[t].size(), r.most_likely[t].size());
    for (size_t k = 0; k < r.most_likely[t].size(); ++k) {
      const double w = r.best_landmark_weight[t][k];
      EXPECT_GE(w, 0.0);
      EXPECT_LE(w, 1.0 + 1e-12);
      if (r.most_likely[t][k] >= 0) {
        EXPECT_EQ(r.best_landmark[t][k], r.most_likely[t][k]);
      } else {
        clutter_with_landmark += r.best_landmark[t][k] >= 0;
        EXPECT_EQ(r.best_landmark[t][k] >= 0, w > 0);
      }
    }
  }
  RecordProperty("clutter_with_a_landmark", static_cast<int>(clutter_with_landmark));
}

// Two pairs of same-class objects 0.7 m apart (and two others), noisy odometry, misses, false
// positives and class confusion: hard decisions made on the drifting estimate stick, EM's
// weights are revised as the map settles. Averaged over the first seeds (one scene can go
// either way; rendezvous_bench_association runs more).
TEST(SemanticSlam, EmBeatsHardAssociationOnCloseSameClassObjects) {
  double rmse[2] = {0, 0}, accuracy[2] = {0, 0}, ate[2] = {0, 0};
  const int seeds = 4;
  for (uint32_t seed = 1; seed <= seeds; ++seed) {
    synthetic::SceneParams sp;
    sp.seed = seed;
    const synthetic::Scene scene = synthetic::MakeScene(sp);
    for (int m = 0; m < 2; ++m) {
      SemanticSlamParams params;
      params.method = m == 0 ? Method::kEm : Method::kHard;
      params.box_sigma_fraction = sp.box_sigma_fraction;
      const synthetic::Metrics metrics =
          synthetic::Evaluate(scene, synthetic::RunScene(scene, params, 5));
      std::printf("seed %u %-4s: rmse %.3f m, ate %.3f m, association accuracy %.3f\n", seed,
                  ToString(params.method).c_str(), metrics.position_rmse_m, metrics.ate_m,
                  metrics.association_accuracy);
      rmse[m] += metrics.position_rmse_m / seeds;
      accuracy[m] += metrics.association_accuracy / seeds;
      ate[m] += metrics.ate_m / seeds;
    }
  }
  EXPECT_LT(rmse[0], 0.5 * rmse[1]);
  EXPECT_LT(ate[0], ate[1]);
  EXPECT_GT(accuracy[0], accuracy[1]);
  std::printf(
      "mean landmark RMSE em %.3f m, hard %.3f m; association accuracy em %.3f, hard %.3f\n",
      rmse[0], rmse[1], accuracy[0], accuracy[1]);
}

TEST(SemanticSlam, ApproximateEStepsAreCounted) {
  synthetic::SceneParams sp;
  sp.keyframes = 20;
  sp.false_positives = 0.0;
  const synthetic::Scene scene = synthetic::MakeScene(sp);
  SemanticSlamParams params;
  params.box_sigma_fraction = sp.box_sigma_fraction;
  const SemanticSlamResults exact = synthetic::RunScene(scene, params);
  EXPECT_EQ(exact.approximate_e_steps, 0);
  EXPECT_GT(exact.e_steps, 20);
  params.e_step.max_exact_size = 1;  // every block with two or more landmarks: K-best
  const SemanticSlamResults approx = synthetic::RunScene(scene, params);
  EXPECT_GT(approx.approximate_e_steps, 0);
  EXPECT_LE(approx.approximate_e_steps, approx.e_steps);
  ASSERT_EQ(approx.most_likely.size(), scene.keyframes.size());
  EXPECT_GE(approx.em_iterations, 1);
}

TEST(SemanticSlam, WindowLimitsTheEStepsOfSolve) {
  synthetic::SceneParams sp;
  sp.keyframes = 12;
  const synthetic::Scene scene = synthetic::MakeScene(sp);
  SemanticSlamParams params;
  params.box_sigma_fraction = sp.box_sigma_fraction;
  SemanticSlam slam(scene.camera, scene.model, params, scene.keyframes.front().T_world_robot);
  for (const auto& kf : scene.keyframes) {
    slam.AddKeyframe(kf.T_prev_this, kf.information, kf.detections);
  }
  const int before = slam.Results().e_steps;
  const SemanticSlamResults windowed = slam.Solve(3);
  EXPECT_EQ(windowed.e_steps - before, 3 * windowed.em_iterations);
  const SemanticSlamResults all = slam.Solve();
  EXPECT_EQ(all.e_steps - windowed.e_steps, 12 * all.em_iterations);
  EXPECT_EQ(all.poses.size(), 12u);
  EXPECT_EQ(all.most_likely.size(), 12u);
}

// A planar robot (MR.CLAM-like) observing point landmarks by range and bearing.
TEST(SemanticSlam, RangeBearingLandmarksAreMapped) {
  std::mt19937 rng(4);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const std::vector<Eigen::Vector3d> truth = {{2, 1, 0}, {-1.5, 2, 0}, {0.5, -2.5, 0}};
  const synthetic::Scene scene = synthetic::MakeScene({});  // for its camera (unused)
  const DetectorModel model = DetectorModel::Uniform(2, 0.95);
  for (Method method : {Method::kEm, Method::kHard}) {
    SemanticSlamParams params;
    params.method = method;
    Pose3 previous = Pose3::FromPlanar(4, 0, M_PI / 2);
    SemanticSlam slam(scene.camera, model, params, previous);
    Vector6 sigma;
    sigma << 0.02, 0.02, 1e-3, 1e-3, 1e-3, 0.01;
    const Matrix6 info = sigma.array().square().inverse().matrix().asDiagonal();
    for (int t = 0; t < 40; ++t) {
      const double a = 2 * M_PI * t / 40;
      const Pose3 T = Pose3::FromPlanar(4 * std::cos(a), 4 * std::sin(a), a + M_PI / 2);
      Vector6 noise;
      for (int i = 0; i < 6; ++i) noise[i] = sigma[i] * gauss(rng);
      const Pose3 odom = (previous.Inverse() * T) * se3::Exp(noise);
      std::vector<Detection> detections;
      for (size_t o = 0; o < truth.size(); ++o) {
        const Eigen::Vector3d p = T.Inverse() * truth[o];
        Detection d;
        d.kind = MeasurementKind::kRangeBearing;
        d.class_id = static_cast<int>(o % 2);
        d.z = Eigen::Vector2d(p.head<2>().norm() + 0.05 * gauss(rng),
                              std::atan2(p.y(), p.x()) + 0.02 * gauss(rng));
        d.covariance = Eigen::Vector2d(0.05 * 0.05, 0.02 * 0.02).asDiagonal();
        detections.push_back(d);
      }
      slam.AddKeyframe(odom, info, detections);
      previous = T;
      if (t % 5 == 4) slam.Solve();
    }
    const SemanticSlamResults r = slam.Solve();
    ASSERT_EQ(r.landmarks.size(), truth.size()) << ToString(method);
    for (size_t o = 0; o < truth.size(); ++o) {
      double best = 1e9;
      for (const auto& l : r.landmarks) best = std::min(best, (l.position - truth[o]).norm());
      EXPECT_LT(best, 0.1) << ToString(method) << " landmark " << o;
    }
  }
}

TEST(SemanticSlam, BadInputIsNamed) {
  const synthetic::Scene scene = synthetic::MakeScene({});
  SemanticSlam slam(scene.camera, scene.model);
  Detection d;
  d.box_size_px = Eigen::Vector2d(10, 10);
  d.class_id = 7;
  EXPECT_THROW(slam.AddKeyframe(Pose3(), Matrix6::Identity(), {d}), ValueError);
  d.class_id = 0;
  slam.AddKeyframe(Pose3(), Matrix6::Identity(), {d});
  Matrix6 info = Matrix6::Identity();
  info(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(slam.AddKeyframe(Pose3(), info, {}), ValueError);
  info = -Matrix6::Identity();
  EXPECT_THROW(slam.AddKeyframe(Pose3(), info, {}), ValueError);
  EXPECT_EQ(slam.num_keyframes(), 1u);
  SemanticSlamParams bad;
  bad.max_em_iterations = 0;
  EXPECT_THROW(SemanticSlam(scene.camera, scene.model, bad), ConfigError);
  DetectorModel wrong = scene.model;
  wrong.confusion.resize(2, 3);
  EXPECT_THROW(SemanticSlam(scene.camera, wrong), ConfigError);
}

// Two same-class landmarks started 0.4 m apart: distinct under the default merge distance, one
// when the class's objects cannot stand closer than 0.5 m (class_min_separation_m).
TEST(SemanticSlam, LandmarksCloserThanTheClassSeparationMerge) {
  const synthetic::Scene scene = synthetic::MakeScene({});
  for (const bool with_separation : {false, true}) {
    SemanticSlamParams params;
    params.method = Method::kHard;
    if (with_separation) params.class_min_separation_m = {0.5, 0.5, 0.5};
    SemanticSlam slam(scene.camera, scene.model, params);
    std::vector<Detection> ds;
    for (double x : {-0.2, 0.2}) {
      // 4 m deep, 0.2 m either side of the optical axis.
      Detection d;
      d.z = Eigen::Vector2d(scene.camera.k[2] + x * scene.camera.fx() / 4.0, scene.camera.k[5]);
      d.box_size_px = Eigen::Vector2d(4, 4);  // narrow: far outside each other's gate
      d.depth_m = 4.0;
      ds.push_back(d);
    }
    slam.AddKeyframe(Pose3(), Matrix6::Identity(), ds);
    ASSERT_EQ(slam.num_landmarks(), 2u);
    slam.Solve();
    EXPECT_EQ(slam.num_landmarks(), with_separation ? 1u : 2u);
  }
  SemanticSlamParams bad;
  bad.class_min_separation_m = {0.5, -1.0};
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("class_min_separation_m"), std::string::npos) << why;
}

// A depth factor (Detection::depth_sigma_m) on a clean scene's detections keeps the mapping
// as good, for EM and hard alike.
TEST(SemanticSlam, DepthFactorsKeepACleanSceneMapped) {
  synthetic::SceneParams sp;
  sp.false_positives = 0.0;
  sp.class_correct = 1.0;
  sp.detection_probability = 1.0;
  sp.pairs = 0;
  sp.singles = 4;
  synthetic::Scene scene = synthetic::MakeScene(sp);
  for (auto& kf : scene.keyframes) {
    for (auto& d : kf.detections) {
      if (std::isfinite(d.depth_m)) d.depth_sigma_m = sp.depth_sigma_fraction * d.depth_m;
    }
  }
  for (Method method : {Method::kEm, Method::kHard}) {
    SemanticSlamParams params;
    params.method = method;
    params.box_sigma_fraction = sp.box_sigma_fraction;
    const synthetic::Metrics m = synthetic::Evaluate(scene, synthetic::RunScene(scene, params));
    EXPECT_EQ(m.matched, 4) << ToString(method);
    EXPECT_LT(m.position_rmse_m, 0.15) << ToString(method);
    EXPECT_GT(m.association_accuracy, 0.95) << ToString(method);
  }
}

}  // namespace
}  // namespace rendezvous::association
