#include "rendezvous/optimizer/candidate_pool.h"

#include <gtest/gtest.h>

#include <limits>

#include "local_map_fixture.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::optimizer {
namespace {

using testing::LocalMapScene;
using testing::LocalMapSceneOptions;
using testing::MakeLocalMapScene;

LocalMapScene ExactScene(int right, uint64_t seed = 11) {
  LocalMapSceneOptions o;
  o.right_candidates = right;
  o.wrong_candidates = 0;
  o.sigma_t_m = o.sigma_r_rad = 0.0;
  return MakeLocalMapScene(seed, o);
}

// A candidate between two nodes of the scene that contradicts the truth by metres.
CandidateEdge WrongEdge(const LocalMapScene& s) {
  CandidateEdge e = s.candidates.front();
  e.T_a_b = e.T_a_b * Pose3::FromPlanar(3.0, -2.0, 1.0);
  return e;
}

TEST(CandidatePool, DropsARepeatedOutlierAfterMaxOutlierMarks) {
  const LocalMapScene s = ExactScene(8);
  LocalMapAlignmentParams p;
  p.max_outlier_marks = 3;
  CandidatePool pool(p);
  for (const auto& c : s.candidates) pool.Add(c);
  const uint64_t wrong = pool.Add(WrongEdge(s));
  for (int call = 1; call <= 3; ++call) {
    const PoolAlignment r = pool.Align(s.a, s.b);
    ASSERT_EQ(r.alignment.termination, LocalMapAlignmentTermination::kAligned) << call;
    EXPECT_EQ(r.inliers.size(), 8u);
    EXPECT_EQ(r.outliers, std::vector<uint64_t>{wrong});
    if (call < 3) {
      EXPECT_TRUE(r.dropped.empty());
      ASSERT_EQ(pool.kept().size(), 9u);
      EXPECT_EQ(pool.kept().back().id, wrong);
      EXPECT_EQ(pool.kept().back().outlier_marks, call);
    } else {
      EXPECT_EQ(r.dropped, std::vector<uint64_t>{wrong});
    }
  }
  ASSERT_EQ(pool.kept().size(), 8u);
  for (const auto& c : pool.kept()) EXPECT_EQ(c.outlier_marks, 0);
  ASSERT_EQ(pool.dropped().size(), 1u);
  EXPECT_EQ(pool.dropped()[0].id, wrong);
  EXPECT_EQ(pool.dropped()[0].outlier_marks, 3);
  // Without it the next alignment has no outlier.
  EXPECT_TRUE(pool.Align(s.a, s.b).outliers.empty());
}

TEST(CandidatePool, ARejectedAlignmentMarksNothing) {
  const LocalMapScene s = ExactScene(2);
  CandidatePool pool;
  for (const auto& c : s.candidates) pool.Add(c);
  pool.Add(WrongEdge(s));
  for (int call = 0; call < 5; ++call) {
    const PoolAlignment r = pool.Align(s.a, s.b);
    EXPECT_EQ(r.alignment.termination, LocalMapAlignmentTermination::kTooFewInliers);
    EXPECT_EQ(r.outliers.size(), 1u);
    EXPECT_TRUE(r.dropped.empty());
  }
  ASSERT_EQ(pool.kept().size(), 3u);
  for (const auto& c : pool.kept()) EXPECT_EQ(c.outlier_marks, 0);
}

TEST(CandidatePool, SkipsCandidatesOutsideTheLocalMaps) {
  const LocalMapScene s = ExactScene(6);
  CandidatePool pool;
  for (const auto& c : s.candidates) pool.Add(c);
  CandidateEdge future = s.candidates.front();
  future.b = 999;  // a node B has not sent yet
  const uint64_t id = pool.Add(future);
  const PoolAlignment r = pool.Align(s.a, s.b);
  EXPECT_EQ(r.alignment.termination, LocalMapAlignmentTermination::kAligned);
  EXPECT_EQ(r.skipped, std::vector<uint64_t>{id});
  EXPECT_EQ(r.inliers.size(), 6u);
  EXPECT_TRUE(r.outliers.empty());
  EXPECT_EQ(pool.kept().size(), 7u);
  EXPECT_EQ(pool.kept().back().outlier_marks, 0);
}

TEST(CandidatePool, RejectsBadEdgesAndParams) {
  CandidatePool pool;
  CandidateEdge e;
  e.a = 1;
  e.b = 2;
  e.information(0, 0) = std::numeric_limits<double>::infinity();
  try {
    pool.Add(e);
    FAIL() << "no ValueError thrown";
  } catch (const ValueError& error) {
    EXPECT_STREQ(error.what(), "pool candidate (a 1 -> b 2): information is not finite");
  }
  EXPECT_TRUE(pool.kept().empty());
  LocalMapAlignmentParams p;
  p.max_outlier_marks = 0;
  EXPECT_THROW(CandidatePool{p}, ConfigError);
}

}  // namespace
}  // namespace rendezvous::optimizer
