// Real data: the segmented PCL milk-carton model found in its scene; wrong models rejected.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/objects/model_alignment.h"
#include "rendezvous/objects/point_cloud_io.h"
#include "rendezvous/objects/segmentation.h"
#include "rendezvous/test_support/data.h"

namespace rendezvous::objects {
namespace {

using Points = std::vector<Eigen::Vector3f>;

struct MilkData {
  Points model, scene;
  std::vector<Segment> clusters;
};

const MilkData& MilkScene() {
  static const MilkData s = [] {
    MilkData x;
    x.model = ReadPcdPoints(DataPath("point_clouds/pcl_test/milk.pcd"));
    x.scene = ReadPcdPoints(DataPath("point_clouds/pcl_test/milk_cartoon_all_small_clorox.pcd"));
    SegmentParams p;
    p.min_points = 200;
    x.clusters = SegmentScene(x.scene, p);
    return x;
  }();
  return s;
}

Points Select(const Points& p, const std::vector<int>& idx) {
  Points out;
  for (int i : idx) out.push_back(p[i]);
  return out;
}

// The best accepted alignment over the clusters; cluster index or -1. With skip >= 0, the
// scene is cropped: clusters within 0.2 m of cluster `skip` (the carton and its fragments) are
// left out.
int Find(const Points& model, const MilkData& s, ModelAlignmentSummary* best, int skip = -1) {
  int found = -1;
  for (size_t c = 0; c < s.clusters.size(); ++c) {
    if (skip >= 0 &&
        (s.clusters[c].centroid_camera - s.clusters[skip].centroid_camera).norm() < 0.2)
      continue;
    // milk.pcd is one view of the carton from this scene's sensor: nearly all of it must be
    // seen (the default 0.5 is for full models seen partly).
    ModelAlignmentParams p;
    p.min_model_coverage = 0.9;
    const ModelAlignmentSummary a = AlignModel(model, Select(s.scene, s.clusters[c].indices), p);
    if (a.termination == ModelAlignmentTermination::kAligned &&
        (found < 0 || a.fitness_rmse_m < best->fitness_rmse_m)) {
      *best = a;
      found = static_cast<int>(c);
    }
  }
  return found;
}

TEST(Milk, UnreadableFileThrowsIoError) {
  EXPECT_THROW(ReadPcdPoints("/nonexistent/milk.pcd"), IoError);
}

TEST(Milk, CartonIsFoundInTheScene) {
  RENDEZVOUS_REQUIRE_DATA("point_clouds/pcl_test/milk.pcd");
  const MilkData& s = MilkScene();
  ASSERT_GE(s.clusters.size(), 2u);
  // The model was segmented from this scene, so it sits at the identity; move it by a known
  // transform so that the alignment has to find it.
  const Pose3 T_moved(
      Eigen::AngleAxisd(0.8, Eigen::Vector3d(0.2, 1, 0.3).normalized()).toRotationMatrix(),
      Eigen::Vector3d(0.3, -0.2, 0.5));
  Points moved;
  for (const Eigen::Vector3f& p : s.model)
    moved.push_back((T_moved * p.cast<double>()).cast<float>());
  ModelAlignmentSummary a;
  ASSERT_GE(Find(moved, s, &a), 0);
  EXPECT_LT(a.fitness_rmse_m, 0.003);
  EXPECT_GT(a.inlier_ratio, 0.95);
  const Pose3 err = a.T_scene_model * T_moved;  // should be the identity
  EXPECT_LT(err.t.norm(), 0.01);
  EXPECT_LT(Eigen::AngleAxisd(err.R).angle(), 2.0 * M_PI / 180);
}

TEST(Milk, WrongModelsAreRejected) {
  RENDEZVOUS_REQUIRE_DATA("point_clouds/pcl_test/milk.pcd");
  const MilkData& s = MilkScene();
  ModelAlignmentSummary a;
  const int carton = Find(s.model, s, &a);
  ASSERT_GE(carton, 0);
  // The scene cropped to exclude the carton: the milk model fits nothing else.
  ModelAlignmentSummary w;
  EXPECT_LT(Find(s.model, s, &w, carton), 0)
      << "accepted: fitness " << w.fitness_rmse_m << " inliers " << w.inlier_ratio << " coverage "
      << w.model_coverage << " scene points " << w.scene_points << " carton fitness "
      << a.fitness_rmse_m;
  // A flat board of another size fits no cluster.
  Points board;
  for (double u = -0.5; u <= 0.5; u += 0.02) {
    for (double v = -0.5; v <= 0.5; v += 0.02) {
      for (int f = 0; f < 6; ++f) {
        Eigen::Vector3d p;
        p[f / 2] = f % 2 ? 0.5 : -0.5;
        p[(f / 2 + 1) % 3] = u;
        p[(f / 2 + 2) % 3] = v;
        board.push_back(p.cwiseProduct(Eigen::Vector3d(0.40, 0.30, 0.05)).cast<float>());
      }
    }
  }
  EXPECT_LT(Find(board, s, &w), 0);
}

}  // namespace
}  // namespace rendezvous::objects
