#include "rendezvous/simulator/object_models.h"

#include <gtest/gtest.h>

namespace rendezvous::simulator {
namespace {

TEST(IntersectRay, HitsTheNearFaceOfABox) {
  const Primitive box{Shape::kBox, Eigen::Vector3d(5, 0, 0), Eigen::Vector3d(2, 2, 2)};
  const auto t = IntersectRay(box, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), 0, 100);
  ASSERT_TRUE(t.has_value());
  EXPECT_DOUBLE_EQ(*t, 4.0);
  EXPECT_FALSE(IntersectRay(box, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY(), 0, 100));
  EXPECT_FALSE(IntersectRay(box, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), 0, 3.5));
}

TEST(IntersectRay, HitsTheSideAndTheCapOfACylinder) {
  const Primitive bin{Shape::kCylinder, Eigen::Vector3d(3, 0, 0), Eigen::Vector3d(1, 1, 2)};
  const auto side = IntersectRay(bin, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), 0, 10);
  ASSERT_TRUE(side.has_value());
  EXPECT_NEAR(*side, 2.5, 1e-12);
  const auto cap = IntersectRay(bin, Eigen::Vector3d(3.2, 0, 5), -Eigen::Vector3d::UnitZ(), 0, 10);
  ASSERT_TRUE(cap.has_value());
  EXPECT_NEAR(*cap, 4.0, 1e-12);
  // Cuts the corner of the bounding square, but misses the curved wall.
  const Eigen::Vector3d o(2.15, 0, 0), d(1, 1, 0);
  EXPECT_FALSE(IntersectRay(bin, o, d, 0, 10).has_value());
  const Primitive square{Shape::kBox, bin.center, bin.size};
  EXPECT_TRUE(IntersectRay(square, o, d, 0, 10).has_value());
}

TEST(BuildObjectClass, CentresTheBoundingBoxAndSamplesTheSurface) {
  for (const ObjectClassSpec& spec : BuiltinObjectClasses()) {
    const ObjectClass c = BuildObjectClass(spec, 300);
    ASSERT_EQ(c.model_points.size(), 300u) << c.name;
    Eigen::Vector3d lo = c.parts[0].Min(), hi = c.parts[0].Max();
    for (const Primitive& p : c.parts) {
      lo = lo.cwiseMin(p.Min());
      hi = hi.cwiseMax(p.Max());
    }
    EXPECT_LT((lo + hi).norm(), 1e-12) << c.name;
    EXPECT_LT((hi - lo - c.extent).norm(), 1e-12) << c.name;
    for (const Eigen::Vector3f& pf : c.model_points) {
      const Eigen::Vector3d p = pf.cast<double>();
      bool on_some = false, buried = false;
      for (const Primitive& part : c.parts) {
        on_some |= part.Contains(p, 1e-5) && !part.Contains(p, -1e-5);
        buried |= part.Contains(p, -1e-5);
      }
      EXPECT_TRUE(on_some && !buried) << c.name << " " << p.transpose();
    }
  }
}

TEST(BuildObjectClass, ModelDependsOnlyOnTheSpec) {
  const ObjectClassSpec chair = *BuiltinObjectClass("chair");
  const ObjectClass a = BuildObjectClass(chair, 50), b = BuildObjectClass(chair, 50);
  for (size_t i = 0; i < a.model_points.size(); ++i) {
    EXPECT_EQ(a.model_points[i], b.model_points[i]);
  }
  EXPECT_FALSE(BuiltinObjectClass("sofa").has_value());
}

TEST(Shape, StringRoundTrip) {
  for (Shape s : {Shape::kBox, Shape::kCylinder}) EXPECT_EQ(ShapeFromString(ToString(s)), s);
  EXPECT_FALSE(ShapeFromString("cone").has_value());
}

}  // namespace
}  // namespace rendezvous::simulator
