// Tests of the point-landmark scores: count, RMSE and association accuracy on a hand-made map.
#include "rendezvous/eval/point_landmark_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

namespace rendezvous::eval {
namespace {

// Two robots, two true landmarks (ids 6 at (0, 0), 7 at (3, 0)); robot 0 sees both from pose
// 0, robot 1 sees landmark 6 twice (poses 0 and 1).
PyfgDataset TwoRobots() {
  PyfgDataset d;
  d.landmarks = {{6, Eigen::Vector2d(0, 0)}, {7, Eigen::Vector2d(3, 0)}};
  d.robots.resize(2);
  for (auto& r : d.robots) r.poses.resize(2);
  auto see = [&](uint32_t r, uint64_t pose, uint64_t id, double x, double y) {
    PyfgLandmarkObservation o;
    o.pose = pose;
    o.landmark = id;
    o.t_robot_landmark = Eigen::Vector2d(x, y);
    d.robots[r].observations.push_back(o);
  };
  see(0, 0, 6, 1, 0);
  see(0, 0, 7, 4, 0);
  see(1, 0, 6, 2, 0);
  see(1, 1, 6, 2.5, 0);
  return d;
}

RelativePoseFactor Sighting(uint32_t r, uint64_t pose, uint64_t landmark, double x) {
  RelativePoseFactor f;
  f.from = Key::Pose(r, pose);
  f.to = Key::Object(r, landmark);
  f.T_from_to = Pose3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x, 0, 0));
  return f;
}

TEST(ScorePointLandmarks, CountsRmseAndAccuracyWithinRobots) {
  const PyfgDataset d = TwoRobots();
  PoseGraph g;
  auto at = [](double x) { return Pose3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x, 0, 0)); };
  g.AddVariable(Key::Pose(0, 0), at(-1));
  g.AddVariable(Key::Object(0, 100), at(0.1));  // landmark 6, 0.1 m off
  g.AddVariable(Key::Object(0, 101), at(3.0));  // landmark 7
  g.AddVariable(Key::Pose(1, 0), at(-2));
  g.AddVariable(Key::Pose(1, 1), at(-2.5));
  g.AddVariable(Key::Object(1, 100), at(0));  // landmark 6
  g.AddVariable(Key::Object(1, 101), at(5));  // a spurious one, beyond the gate
  g.AddFactor(Sighting(0, 0, 100, 1));
  g.AddFactor(Sighting(0, 0, 101, 4));
  g.AddFactor(Sighting(1, 0, 100, 2));
  g.AddFactor(Sighting(1, 1, 101, 2.5));  // wrongly associated
  const std::map<uint32_t, Sim3> frame = {{0, Sim3()}, {1, Sim3()}};
  const Json j = ScorePointLandmarks(g, g.estimates(), d, frame, {{0}, {1}}, 1.0);
  EXPECT_EQ(j["count"].get<size_t>(), 4u);
  EXPECT_EQ(j["true_count"].get<size_t>(), 2u);
  EXPECT_EQ(j["matched"].get<size_t>(), 3u);
  EXPECT_NEAR(j["position_rmse_m"].get<double>(), std::sqrt(0.01 / 3), 1e-9);
  const Json& a = j["association_accuracy"];
  EXPECT_EQ(a["sightings"].get<size_t>(), 4u);
  EXPECT_EQ(a["correct"].get<size_t>(), 3u);
  EXPECT_NEAR(a["within_robots"].get<double>(), 0.75, 1e-12);
  EXPECT_NEAR(a["per_robot"]["robot1"].get<double>(), 0.5, 1e-12);
  // By sightings, robot 1's spurious landmark 101 (one sighting of 6) takes id 7: still wrong.
  EXPECT_NEAR(a["within_robots_by_sightings"].get<double>(), 0.75, 1e-12);
  EXPECT_TRUE(a["across_robots"].is_null());
  EXPECT_EQ(a["joins"].get<size_t>(), 0u);
}

TEST(ScorePointLandmarks, JoinedCopiesCountOnceAndJoinsAreChecked) {
  const PyfgDataset d = TwoRobots();
  PoseGraph g;
  auto at = [](double x) { return Pose3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x, 0, 0)); };
  g.AddVariable(Key::Pose(0, 0), at(-1));
  g.AddVariable(Key::Object(0, 6), at(0));
  g.AddVariable(Key::Object(0, 7), at(3));
  g.AddVariable(Key::Pose(1, 0), at(-2));
  g.AddVariable(Key::Pose(1, 1), at(-2.5));
  g.AddVariable(Key::Object(1, 6), at(0));
  g.AddFactor(Sighting(0, 0, 6, 1));
  g.AddFactor(Sighting(0, 0, 7, 4));
  g.AddFactor(Sighting(1, 0, 6, 2));
  // Robot 1's second sighting has no factor: unassociated, and wrong.
  RelativePoseFactor join;
  join.from = Key::Object(0, 6);
  join.to = Key::Object(1, 6);
  g.AddFactor(join);
  RelativePoseFactor wrong = join;
  wrong.from = Key::Object(0, 7);
  g.AddFactor(wrong);
  const std::map<uint32_t, Sim3> frame = {{0, Sim3()}, {1, Sim3()}};
  const Json j = ScorePointLandmarks(g, g.estimates(), d, frame, {{0, 1}}, 1.0);
  // 6 (0), 7 (0) and 6 (1) all joined into one set: one landmark.
  EXPECT_EQ(j["count"].get<size_t>(), 1u);
  const Json& a = j["association_accuracy"];
  EXPECT_EQ(a["unassociated"].get<size_t>(), 1u);
  EXPECT_EQ(a["joins"].get<size_t>(), 2u);
  EXPECT_EQ(a["joins_correct"].get<size_t>(), 1u);
  EXPECT_NEAR(a["across_robots"].get<double>(), 0.5, 1e-12);
}

}  // namespace
}  // namespace rendezvous::eval
