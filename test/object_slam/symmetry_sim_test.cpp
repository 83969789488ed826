// Yaw symmetry detected on the simulator's built-in class models.
#include <gtest/gtest.h>

#include "rendezvous/object_slam/symmetry.h"
#include "rendezvous/simulator/object_models.h"

namespace rendezvous::object_slam {
namespace {

YawSymmetry OfClass(const std::string& name) {
  const auto spec = simulator::BuiltinObjectClass(name);
  EXPECT_TRUE(spec.has_value()) << name;
  return DetectYawSymmetry(simulator::BuildObjectClass(*spec, 500).model_points, 0.01);
}

TEST(SymmetryOfSimulatedClasses, CatalogueClasses) {
  EXPECT_TRUE(OfClass("bin").continuous());  // a cylinder
  EXPECT_EQ(OfClass("chair").order, 1);      // the backrest breaks every rotation
  const int box = OfClass("box").order;
  EXPECT_TRUE(box == 2 || box == 4) << box;
  EXPECT_EQ(OfClass("table").order % 2, 0);
}

}  // namespace
}  // namespace rendezvous::object_slam
