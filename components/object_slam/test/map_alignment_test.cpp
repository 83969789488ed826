#include "rendezvous/object_slam/map_alignment.h"

#include <gtest/gtest.h>

#include <random>

#include "rendezvous/interfaces/errors.h"
#include "synthetic_fixture.h"

namespace rendezvous::object_slam {
namespace {

double AngleOf(const Matrix3& R) { return so3::Log(R).norm(); }

std::vector<YawSymmetry> Symmetries() {
  std::vector<YawSymmetry> s;
  for (const auto& c : testing::SyntheticClasses()) s.push_back(c.symmetry);
  return s;
}

// Robot b's frame 8 m away and turned by 2 rad; b has mapped five of a's six objects and one
// a never saw, listed in another order, each symmetric object by another group element.
TEST(MapAlignment, RecoversTheFramesOfTwoListsOfTheSameObjects) {
  const Pose3 T_world_a(Rz(0.3), Eigen::Vector3d(-1, 0.5, 0));
  const Pose3 T_world_b(Rz(2.3), Eigen::Vector3d(7, -1, 0));
  const auto la = testing::ListIn(T_world_a, {0, 1, 2, 3, 4, 5});
  auto lb = testing::ListIn(T_world_b, {6, 5, 3, 2, 1, 0});
  for (auto& o : lb) {
    const int order = testing::SyntheticClasses()[o.class_id].symmetry.order;
    if (order != 1) o.T_odom_object.R = o.T_odom_object.R * Rz(order == 0 ? 1.1 : M_PI);
  }
  const MapAlignmentSummary m = AlignObjectMaps(la, lb, Symmetries());
  ASSERT_EQ(m.termination, MapAlignmentTermination::kAligned) << m.message;
  const Pose3 truth_ab = T_world_a.Inverse() * T_world_b;
  EXPECT_LT((m.T_a_b.t - truth_ab.t).norm(), 1e-6);
  EXPECT_LT(AngleOf(m.T_a_b.R.transpose() * truth_ab.R), 1e-6);
  ASSERT_EQ(m.inliers.size(), 5u);
  for (const auto& p : m.inliers) EXPECT_EQ(p.a, p.b) << "a wrong pair";  // same object, same index
  const auto constraints = ObjectConstraints(0, la, 1, lb, m, Symmetries());
  ASSERT_EQ(constraints.size(), 5u);
  for (const auto& f : constraints) {
    EXPECT_TRUE(f.from == Key::Object(0, f.to.index));
    EXPECT_TRUE(f.to == Key::Object(1, f.to.index));
    EXPECT_LT(f.T_from_to.t.norm(), 1e-12);  // the two landmarks are one object
  }
}

TEST(MapAlignment, RejectsUnrelatedMaps) {
  const auto la = testing::ListIn(Pose3(), {0, 1, 2, 3, 4, 5, 6});
  // A "map" of the same classes scattered at random: no consistent alignment of 3 objects.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-15, 15), yaw(-M_PI, M_PI);
  std::vector<SharedObject> lb = la;
  for (auto& o : lb)
    o.T_odom_object = Pose3(Rz(yaw(rng)), Eigen::Vector3d(u(rng), u(rng), o.T_odom_object.t.z()));
  const MapAlignmentSummary m = AlignObjectMaps(la, lb, Symmetries());
  EXPECT_EQ(m.termination, MapAlignmentTermination::kTooFewInliers) << m.message;
  EXPECT_NE(m.message.find("3 needed"), std::string::npos) << m.message;
  EXPECT_TRUE(ObjectConstraints(0, la, 1, lb, m, Symmetries()).empty());
}

TEST(MapAlignment, ListsWithoutACommonClassHaveNoCandidates) {
  EXPECT_EQ(AlignObjectMaps({}, {}, Symmetries()).termination,
            MapAlignmentTermination::kNoCandidates);
  // a holds only class 0, b only class 1: no pair to hypothesise from.
  auto la = testing::ListIn(Pose3(), {0, 1, 2, 3, 4, 5, 6});
  auto lb = la;
  for (auto& o : la) o.class_id = 0;
  for (auto& o : lb) o.class_id = 1;
  const MapAlignmentSummary m = AlignObjectMaps(la, lb, Symmetries());
  EXPECT_EQ(m.termination, MapAlignmentTermination::kNoCandidates);
  EXPECT_EQ(m.candidates, 0);
  EXPECT_EQ(m.message, "no object class mapped by both robots");
  EXPECT_TRUE(ObjectConstraints(0, la, 1, lb, m, Symmetries()).empty());
}

TEST(MapAlignment, TerminationNames) {
  EXPECT_EQ(ToString(MapAlignmentTermination::kAligned), "aligned");
  EXPECT_EQ(ToString(MapAlignmentTermination::kNoCandidates), "no_candidates");
  EXPECT_EQ(ToString(MapAlignmentTermination::kTooFewInliers), "too_few_inliers");
}

TEST(MapAlignment, BadParamsAndClasses) {
  MapAlignmentParams p;
  p.min_inliers = 0;
  EXPECT_THROW(AlignObjectMaps({}, {}, {}, p), ConfigError);
  SharedObject o;
  o.class_id = 9;
  EXPECT_THROW(AlignObjectMaps({o}, {}, {YawSymmetry{}}), ProblemError);
  // Constraints of an alignment that names an object the lists do not hold.
  MapAlignmentSummary m;
  m.termination = MapAlignmentTermination::kAligned;
  m.inliers.push_back({7, 7, Matrix3::Identity()});
  try {
    ObjectConstraints(0, {}, 1, {}, m, {YawSymmetry{}});
    FAIL() << "no ProblemError thrown";
  } catch (const ProblemError& e) {
    EXPECT_STREQ(e.what(), "alignment refers to unknown object 7");
  }
}

}  // namespace
}  // namespace rendezvous::object_slam
