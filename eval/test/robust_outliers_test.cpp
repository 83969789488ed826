// PCM + GNC-TLS on the shared grid1000 outlier graphs (dpgo_ros) split among 10 robots: the
// issue's targets against gt_info.xml.
#include <gtest/gtest.h>

#include "rendezvous/eval/loop_closure_truth.h"
#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/optimizer/robust_solve.h"
#include "rendezvous/test_support/data.h"

namespace rendezvous::eval {
namespace {

double RobustOutliersOptimum(const PoseGraph& g) {
  std::vector<Pose3> poses = optimizer::ChordalInitialization(g);
  optimizer::SolveCentralized(g, &poses);
  return optimizer::ChordalCost(g, poses);
}

void CheckRobustOutliers(const std::string& folder, bool distributed) {
  const std::string dir = "multi_robot/outliers/" + folder;
  RENDEZVOUS_REQUIRE_DATA(dir + "/measurements.g2o");
  const PoseGraph g = SplitIntoRobots(LoadGraph(DataPath(dir + "/measurements.g2o")), 10);
  const LoopClosureTruth truth = ReadLoopClosureTruth(DataPath(dir + "/gt_info.xml"));
  optimizer::RobustParams p;
  p.mode = optimizer::RobustMode::kPcmGnc;
  p.distributed = distributed;
  p.dgs.refine = true;
  const optimizer::RobustResult r = optimizer::RejectOutliers(g, p);
  const RejectionScore s = ScoreRejection(truth, r.rejected);
  EXPECT_GE(s.precision, 0.99) << folder;
  EXPECT_GE(s.recall, 0.95) << folder;
  // Odometry (the first 999 edges) is never rejected.
  for (size_t k = 0; k < 999; ++k) ASSERT_FALSE(r.rejected[k]) << k;
  std::vector<bool> outlier(g.NumFactors(), false);
  for (size_t e : truth.outliers) outlier[e - 1] = true;
  const double inliers_only =
      RobustOutliersOptimum(optimizer::WithoutFactors(g, outlier, 1e-6, nullptr));
  EXPECT_NEAR(RobustOutliersOptimum(r.kept), inliers_only, 0.01 * inliers_only) << folder;
}

TEST(RobustOutliers, Grid1000TenPercentCentralized) {
  CheckRobustOutliers("grid1000_10p_outliers", false);
}
TEST(RobustOutliers, Grid1000ThirtyPercentCentralized) {
  CheckRobustOutliers("grid1000_30p_outliers", false);
}
TEST(RobustOutliers, Grid1000ThirtyPercentDistributed) {
  CheckRobustOutliers("grid1000_30p_outliers", true);
}

}  // namespace
}  // namespace rendezvous::eval
