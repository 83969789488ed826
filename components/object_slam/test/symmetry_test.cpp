#include "rendezvous/object_slam/symmetry.h"

#include <gtest/gtest.h>

#include <cmath>

namespace rendezvous::object_slam {
namespace {

using Cloud = std::vector<Eigen::Vector3f>;

// Surface points of an axis-aligned box centred at c with half sizes h, on a 2 cm grid.
void AddBox(const Eigen::Vector3f& c, const Eigen::Vector3f& h, Cloud* out) {
  constexpr float kStep = 0.02f;
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (float sign : {-1.0f, 1.0f}) {
      for (float a = -h[u]; a <= h[u] + 1e-6f; a += kStep) {
        for (float b = -h[v]; b <= h[v] + 1e-6f; b += kStep) {
          Eigen::Vector3f p;
          p[axis] = sign * h[axis];
          p[u] = a;
          p[v] = b;
          out->push_back(c + p);
        }
      }
    }
  }
}

Cloud Box(float x, float y, float z) {
  Cloud c;
  AddBox(Eigen::Vector3f::Zero(), Eigen::Vector3f(x, y, z) / 2, &c);
  return c;
}

// A cylinder's side and lids, radius r, height h.
Cloud Cylinder(float r, float h) {
  Cloud c;
  for (float z = -h / 2; z <= h / 2 + 1e-6f; z += 0.02f) {
    for (int i = 0; i < 120; ++i) {
      const float a = static_cast<float>(2 * M_PI * i / 120);
      c.emplace_back(r * std::cos(a), r * std::sin(a), z);
    }
  }
  for (float rr = 0.02f; rr < r; rr += 0.02f) {
    for (int i = 0; i < 120; ++i) {
      const float a = static_cast<float>(2 * M_PI * i / 120);
      for (float z : {-h / 2, h / 2}) c.emplace_back(rr * std::cos(a), rr * std::sin(a), z);
    }
  }
  return c;
}

// A seat with a backrest on one side: no rotation about z maps it onto itself.
Cloud Chair() {
  Cloud c;
  AddBox(Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(0.22f, 0.22f, 0.03f), &c);
  AddBox(Eigen::Vector3f(-0.2f, 0, 0.25f), Eigen::Vector3f(0.02f, 0.22f, 0.22f), &c);
  return c;
}

// A rectangular top on four legs.
Cloud Table() {
  Cloud c;
  AddBox(Eigen::Vector3f(0, 0, 0.35f), Eigen::Vector3f(0.6f, 0.4f, 0.02f), &c);
  for (float sx : {-1.0f, 1.0f}) {
    for (float sy : {-1.0f, 1.0f})
      AddBox(Eigen::Vector3f(sx * 0.55f, sy * 0.35f, 0), Eigen::Vector3f(0.02f, 0.02f, 0.33f), &c);
  }
  return c;
}

TEST(Symmetry, ShapesOfKnownSymmetry) {
  EXPECT_TRUE(DetectYawSymmetry(Cylinder(0.2f, 0.5f), 0.01).continuous());  // a bin
  EXPECT_EQ(DetectYawSymmetry(Chair(), 0.01).order, 1);  // the backrest breaks every rotation
  EXPECT_EQ(DetectYawSymmetry(Box(0.6f, 0.3f, 0.3f), 0.01).order, 2);  // a long box
  EXPECT_EQ(DetectYawSymmetry(Box(0.4f, 0.4f, 0.3f), 0.01).order, 4);  // a square one
  EXPECT_EQ(DetectYawSymmetry(Table(), 0.01).order, 2);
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
