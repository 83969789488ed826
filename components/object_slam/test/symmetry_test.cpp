#include "rendezvous/object_slam/symmetry.h"

#include <gtest/gtest.h>

#include "rendezvous/simulator/object_models.h"

namespace rendezvous::object_slam {
namespace {

YawSymmetry OfClass(const std::string& name) {
  const auto spec = simulator::BuiltinObjectClass(name);
  EXPECT_TRUE(spec.has_value()) << name;
  return DetectYawSymmetry(simulator::BuildObjectClass(*spec, 500).model_points, 0.01);
}

TEST(Symmetry, CatalogueClasses) {
  EXPECT_TRUE(OfClass("bin").continuous());  // a cylinder
  EXPECT_EQ(OfClass("chair").order, 1);      // the backrest breaks every rotation
  const int box = OfClass("box").order;
  EXPECT_TRUE(box == 2 || box == 4) << box;
  EXPECT_EQ(OfClass("table").order % 2, 0);
}

TEST(Symmetry, NearestEquivalentPicksTheClosestGroupElement) {
  const YawSymmetry two{2};
  const Matrix3 R = Rz(0.1);
  EXPECT_LT((NearestEquivalent(R, Rz(M_PI), two) - Rz(0.1 + M_PI)).norm(), 1e-12);
  EXPECT_LT((NearestEquivalent(R, Rz(0.2), two) - R).norm(), 1e-12);
  const YawSymmetry none{1};
  EXPECT_LT((NearestEquivalent(R, Rz(M_PI), none) - R).norm(), 1e-12);
  const YawSymmetry cyl{0};
  EXPECT_LT((NearestEquivalent(R, Rz(-2.0), cyl) - Rz(-2.0)).norm(), 1e-9);
}

TEST(Symmetry, TooFewPointsMeansNoSymmetry) { EXPECT_EQ(DetectYawSymmetry({}, 0.01).order, 1); }

}  // namespace
}  // namespace rendezvous::object_slam
