// Object models from several keyframes: voxel grid, association, frames.
#include "rendezvous/discovery/object_modeler.h"

#include <gtest/gtest.h>

#include <cmath>

#include "rendezvous/interfaces/errors.h"
#include "synthetic.h"

namespace rendezvous::discovery {
namespace {

// The visible part of a box from a sensor: its points with a positive dot product between the
// face normal and the direction to the sensor, in the sensor frame.
std::vector<Eigen::Vector3f> View(const std::vector<Eigen::Vector3f>& box_world,
                                  const Eigen::Vector3f& centre, const Pose3& T_world_sensor) {
  const Eigen::Vector3f eye = T_world_sensor.t.cast<float>();
  std::vector<Eigen::Vector3f> out;
  for (const auto& p : box_world) {
    const Eigen::Vector3f d = p - centre;
    Eigen::Vector3f n = Eigen::Vector3f::Zero();
    Eigen::Index axis;
    d.cwiseAbs().maxCoeff(&axis);
    n[axis] = d[axis] > 0 ? 1.f : -1.f;
    if (n.dot(eye - p) > 0) {
      out.push_back((T_world_sensor.Inverse() * p.cast<double>()).cast<float>());
    }
  }
  return out;
}

TEST(ModelerParams, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(ModelerParams{}.IsValid(&why)) << why;
  ModelerParams bad;
  bad.voxel_size_m = 0;
  EXPECT_THROW(ObjectModeler{bad}, ConfigError);
}

TEST(VoxelGridFilter, OnePointPerVoxelAtTheCentroid) {
  const auto out = VoxelGridFilter(
      {{0.001f, 0.001f, 0.001f}, {0.003f, 0.003f, 0.003f}, {0.012f, 0, 0}, {NAN, 0, 0}}, 0.01);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_TRUE(out[0].isApprox(Eigen::Vector3f(0.002f, 0.002f, 0.002f)));
  EXPECT_TRUE(out[1].isApprox(Eigen::Vector3f(0.012f, 0, 0)));
}

TEST(ObjectModeler, TwoViewsOfABoxFromKnownPosesMakeOneModel) {
  const test::Box box{{0.9f, -0.1f, 0.f}, {1.1f, 0.1f, 0.2f}};
  const Eigen::Vector3f centre(1.f, 0.f, 0.1f);
  const auto surface = test::BoxSurface(box, 0.004f);
  // Two sensors looking at the box from the front-left and the front-right.
  const Pose3 T_a = Pose3::FromPlanar(0.f, 0.6f, -0.5);
  const Pose3 T_b = Pose3::FromPlanar(0.f, -0.6f, 0.5);
  const auto view_a = View(surface, centre, Pose3(T_a.R, T_a.t + Eigen::Vector3d(0, 0, 0.5)));
  const auto view_b = View(surface, centre, Pose3(T_b.R, T_b.t + Eigen::Vector3d(0, 0, 0.5)));
  ObjectModeler modeler;
  const int a = modeler.AddSegment(Pose3(T_a.R, T_a.t + Eigen::Vector3d(0, 0, 0.5)), view_a, 0);
  const int b = modeler.AddSegment(Pose3(T_b.R, T_b.t + Eigen::Vector3d(0, 0, 0.5)), view_b, 1);
  EXPECT_EQ(a, b);
  ASSERT_EQ(modeler.models().size(), 1u);
  const ObjectModel& m = modeler.models()[0];
  EXPECT_EQ(m.num_observations(), 2);
  EXPECT_EQ(m.keyframes(), (std::vector<int>{0, 1}));
  // The two views see the front, both sides and the top: the model spans the whole box width.
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
  for (const auto& p : m.Points()) {
    const Eigen::Vector3f w = (m.T_world_object() * p.cast<double>()).cast<float>();
    lo = lo.cwiseMin(w);
    hi = hi.cwiseMax(w);
  }
  EXPECT_NEAR(lo.y(), -0.1, 0.01);
  EXPECT_NEAR(hi.y(), 0.1, 0.01);
  EXPECT_NEAR(hi.z(), 0.2, 0.01);
  // Voxelised: fewer points than the raw views, and at most one per 5 mm voxel.
  EXPECT_LT(m.NumVoxels(), view_a.size() + view_b.size());
  EXPECT_EQ(m.Points().size(), m.NumVoxels());
}

TEST(ObjectModeler, DistantSegmentsStartNewModels) {
  ObjectModeler modeler;
  const std::vector<Eigen::Vector3f> blob{{0, 0, 1}, {0.01f, 0, 1}, {0, 0.01f, 1}};
  std::vector<Eigen::Vector3f> far;
  for (const auto& p : blob) far.push_back(p + Eigen::Vector3f(1, 0, 0));
  EXPECT_EQ(modeler.AddSegment(Pose3(), blob), 0);
  EXPECT_EQ(modeler.AddSegment(Pose3(), far), 1);
  // The same blob seen from a sensor moved by 0.5 m along x joins the first model.
  std::vector<Eigen::Vector3f> moved;
  for (const auto& p : blob) moved.push_back(p - Eigen::Vector3f(0.5f, 0, 0));
  EXPECT_EQ(modeler.AddSegment(Pose3(Eigen::Matrix3d::Identity(), {0.5, 0, 0}), moved), 0);
  EXPECT_EQ(modeler.AddSegment(Pose3(), {{NAN, NAN, NAN}}), -1);
  EXPECT_EQ(modeler.models().size(), 2u);
}

}  // namespace
}  // namespace rendezvous::discovery
