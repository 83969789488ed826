// Compact model descriptors: size, round trip and hostile values.
#include "rendezvous/discovery/model_descriptor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "rendezvous/interfaces/errors.h"
#include "synthetic.h"

namespace rendezvous::discovery {
namespace {

ObjectModel BoxModel() {
  ObjectModel m(3, Eigen::Vector3d(1, 2, 3), 0.005);
  std::vector<Eigen::Vector3d> pts;
  for (const auto& p :
       test::BoxSurface({Eigen::Vector3f(0.5, 1.5, 2.5), Eigen::Vector3f(1.0, 2.0, 3.0)}, 0.01f))
    pts.push_back(p.cast<double>());
  m.Add(pts, 4);
  m.Add(pts, 7);
  return m;
}

std::string MessageOf(const ModelDescriptor& d) {
  try {
    Validate(d);
  } catch (const MessageError& e) {
    return e.what();
  }
  return "";
}

TEST(ModelDescriptor, VoxelisesAndRoundTripsToTheMillimetre) {
  const ObjectModel m = BoxModel();
  const ModelDescriptor d = Describe(m, Eigen::Vector3d(0, -2, 0), 0.02);
  EXPECT_EQ(d.id, 3);
  EXPECT_TRUE(d.up_odom.isApprox(Eigen::Vector3d(0, -1, 0)));
  EXPECT_EQ(d.keyframes, (std::vector<uint32_t>{4, 7}));
  EXPECT_EQ(d.num_observations, 2u);
  EXPECT_NO_THROW(Validate(d));
  // A 0.5 m box surface at 2 cm: about 6 * 25^2 voxels, far fewer than the model's.
  EXPECT_LT(d.NumPoints(), m.NumVoxels() / 3);
  EXPECT_GT(d.NumPoints(), 3000u);
  const std::vector<Eigen::Vector3f> back = DescriptorPoints(d);
  const std::vector<Eigen::Vector3f> voxels = VoxelGridFilter(m.Points(), 0.02);
  ASSERT_EQ(back.size(), voxels.size());
  for (std::size_t i = 0; i < back.size(); ++i) EXPECT_LT((back[i] - voxels[i]).norm(), 1e-3f);
  EXPECT_EQ(PayloadBytes(d), 104 + 6 * d.NumPoints() + 2 * 4);
}

TEST(ModelDescriptor, ThinsToMaxPoints) {
  const ModelDescriptor d = Describe(BoxModel(), Eigen::Vector3d::UnitZ(), 0.02, 1000);
  EXPECT_LE(d.NumPoints(), 1000u);
  EXPECT_GT(d.NumPoints(), 700u);
  EXPECT_THROW(Describe(BoxModel(), Eigen::Vector3d::UnitZ(), 0.0), ValueError);
  EXPECT_THROW(Describe(BoxModel(), Eigen::Vector3d::UnitZ(), 0.02, kMaxDescriptorPoints + 1),
               ValueError);
}

TEST(ModelDescriptor, HostileValuesAreNamed) {
  const ModelDescriptor good = Describe(BoxModel(), Eigen::Vector3d::UnitZ(), 0.05);
  ModelDescriptor d = good;
  d.xyz_mm.pop_back();
  EXPECT_NE(MessageOf(d).find("not a multiple of 3"), std::string::npos) << MessageOf(d);
  d = good;
  d.xyz_mm.assign(3 * (kMaxDescriptorPoints + 1), 0);
  EXPECT_NE(MessageOf(d).find("above the limit"), std::string::npos);
  d = good;
  d.T_odom_object.t.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(MessageOf(d).find("non-finite pose"), std::string::npos);
  d = good;
  d.T_odom_object.R(0, 0) = 2;
  EXPECT_NE(MessageOf(d).find("not a rotation"), std::string::npos);
  d = good;
  d.up_odom = Eigen::Vector3d(0, 0, 2);
  EXPECT_NE(MessageOf(d).find("up is not a unit vector"), std::string::npos);
  d = good;
  d.voxel_m = -1;
  EXPECT_NE(MessageOf(d).find("voxel_m"), std::string::npos);
  d = good;
  d.keyframes.assign(kMaxDescriptorKeyframes + 1, 0);
  EXPECT_NE(MessageOf(d).find("keyframes"), std::string::npos);
}

}  // namespace
}  // namespace rendezvous::discovery
