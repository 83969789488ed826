#include "rendezvous/cloud_exchange/voxel_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace rendezvous::cloud_exchange {
namespace {

TEST(VoxelFilter, PointsOfOneVoxelBecomeTheirCentroid) {
  const auto out = VoxelFilter({{0.01f, 0.01f, 0.01f}, {0.03f, 0.03f, 0.03f}}, 0.05);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].x(), 0.02f, 1e-6);
  EXPECT_NEAR(out[0].z(), 0.02f, 1e-6);
}

TEST(VoxelFilter, NeighbouringVoxelsStayApartAcrossZero) {
  // floor(), not truncation: -0.01 and 0.01 are in different voxels.
  const auto out = VoxelFilter({{-0.01f, 0.f, 0.f}, {0.01f, 0.f, 0.f}, {0.06f, 0.f, 0.f}}, 0.05);
  EXPECT_EQ(out.size(), 3u);
}

TEST(VoxelFilter, DenseCloudShrinksToOnePointPerVoxel) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 100; ++i) {
    for (int j = 0; j < 100; ++j) pts.emplace_back(i * 0.01f, j * 0.01f, 0.f);  // 1 m x 1 m at 1 cm
  }
  EXPECT_EQ(VoxelFilter(pts, 0.05).size(), 400u);  // 20 x 20 voxels
}

TEST(VoxelFilter, NonFinitePointsAreSkipped) {
  VoxelGrid g(0.05);
  g.Insert(std::vector<Eigen::Vector3f>{{std::numeric_limits<float>::quiet_NaN(), 0.f, 0.f},
                                        {std::numeric_limits<float>::infinity(), 0.f, 0.f},
                                        {1e30f, 0.f, 0.f},
                                        {0.f, 0.f, 0.f}});
  EXPECT_EQ(g.size(), 1u);
  EXPECT_EQ(g.skipped(), 3u);
}

TEST(VoxelFilter, OutputIsDeterministic) {
  std::vector<Eigen::Vector3f> pts = {{1.f, 2.f, 3.f}, {-1.f, 0.5f, 0.f}, {0.2f, -3.f, 1.f}};
  const auto a = VoxelFilter(pts, 0.05);
  std::swap(pts[0], pts[2]);
  const auto b = VoxelFilter(pts, 0.05);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]);
}

}  // namespace
}  // namespace rendezvous::cloud_exchange
