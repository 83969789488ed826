#include "rendezvous/frontend/centroid_landmarks.h"

#include <gtest/gtest.h>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::frontend {
namespace {

BoxPoints Seen(const std::string& cls, const Eigen::Vector3d& centroid_camera) {
  BoxPoints o;
  o.class_name = cls;
  o.score = 0.5;
  o.centroid_camera = centroid_camera;
  for (int i = -5; i <= 5; ++i)
    o.points_camera.push_back(centroid_camera + Eigen::Vector3d(0.1 * i, 0, 0));
  return o;
}

TEST(CentroidLandmarkParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(CentroidLandmarkParams().IsValid(&why)) << why;
  CentroidLandmarkParams p;
  p.association_distance_m = 0;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("association_distance_m"), std::string::npos);
  EXPECT_THROW(CentroidLandmarkMap{p}, ConfigError);
}

TEST(CentroidLandmarkMap, AssociatesInTheWorldFrame) {
  CentroidLandmarkMap map;
  // The same world point (1, 0, 2) seen from two camera poses, with +-2 cm noise.
  const Pose3 T_world_a;
  const Pose3 T_world_b(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.5, 0, 0));
  EXPECT_EQ(map.Add(0, T_world_a, Seen("cabinet", {1.02, 0, 2})), 0u);
  EXPECT_EQ(map.Add(1, T_world_b, Seen("cabinet", {0.48, 0, 2})), 0u);
  EXPECT_EQ(map.Add(2, T_world_a, Seen("cabinet", {1.0, 0, 2})), 0u);
  // Same place, other class: its own landmark. Far away, same class: a new landmark.
  EXPECT_EQ(map.Add(3, T_world_a, Seen("chair", {1.0, 0, 2})), 1u);
  EXPECT_EQ(map.Add(4, T_world_a, Seen("cabinet", {5.0, 0, 2})), 2u);
  ASSERT_EQ(map.landmarks().size(), 3u);
  const CentroidLandmark& c = map.landmarks()[0];
  EXPECT_EQ(c.frames, (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_TRUE(c.position_world.isApprox(Eigen::Vector3d(1.0, 0, 2), 1e-9));
  EXPECT_NEAR(c.scatter(0, 0), (0.02 * 0.02 * 2) / 2.0, 1e-12);
  const double floor2 = CentroidLandmarkParams().position_sigma_floor_m *
                        CentroidLandmarkParams().position_sigma_floor_m;
  EXPECT_NEAR(c.covariance(0, 0), c.scatter(0, 0) / 3.0 + floor2, 1e-12);
  EXPECT_NEAR(c.covariance(1, 1), floor2, 1e-12);
  EXPECT_NEAR(c.extent_world_m.x(), 1.04, 0.05);
  // Seen once: the wide prior.
  const double s = CentroidLandmarkParams().single_observation_sigma_m;
  EXPECT_NEAR(map.landmarks()[1].covariance(2, 2), s * s, 1e-12);
  const auto confirmed = map.Confirmed();
  ASSERT_EQ(confirmed.size(), 1u);
  EXPECT_EQ(confirmed[0].class_name, "cabinet");
}

}  // namespace
}  // namespace rendezvous::frontend
