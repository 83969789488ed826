#include "rendezvous/interfaces/camera_info.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "rendezvous/interfaces/pixel_box.h"

namespace rendezvous {
namespace {

CameraInfo Camera() { return CameraInfo::Pinhole(64, 48, 50.0, 52.0, 32.0, 24.0); }

std::string WhyInvalid(const CameraInfo& c) {
  std::string why;
  EXPECT_FALSE(c.IsValid(&why));
  return why;
}

TEST(CameraInfo, PinholeIsValidAndUndistorted) {
  const CameraInfo c = Camera();
  std::string why;
  EXPECT_TRUE(c.IsValid(&why)) << why;
  EXPECT_FALSE(c.HasDistortion());
  EXPECT_EQ(c.fx(), 50.0);
  EXPECT_EQ(c.fy(), 52.0);
  EXPECT_EQ(c.cx(), 32.0);
  EXPECT_EQ(c.cy(), 24.0);
  EXPECT_EQ(c.distortion_model, "plumb_bob");
  EXPECT_EQ(c.d.size(), 5u);
}

TEST(CameraInfo, DefaultIsInvalid) {
  EXPECT_NE(WhyInvalid(CameraInfo()).find("width"), std::string::npos);
}

TEST(CameraInfo, ProjectAndRayAreInverse) {
  const CameraInfo c = Camera();
  const Eigen::Vector3d p(0.3, -0.2, 2.0);
  const Eigen::Vector2d uv = c.Project(p);
  EXPECT_NEAR(uv.x(), 50.0 * 0.15 + 32.0, 1e-12);
  EXPECT_NEAR(uv.y(), 52.0 * -0.1 + 24.0, 1e-12);
  EXPECT_LT((c.Ray(uv.x(), uv.y()) - p.normalized()).norm(), 1e-12);
  EXPECT_TRUE(c.InImage(uv));
  EXPECT_FALSE(c.InImage(Eigen::Vector2d(64.0, 10.0)));
  EXPECT_FALSE(c.InImage(Eigen::Vector2d(-0.1, 10.0)));
}

TEST(CameraInfo, BackprojectIsProjectInverseAtTheDepth) {
  CameraInfo c = Camera();
  c.k[1] = 2.0;  // with skew too
  const Eigen::Vector3d p(0.3, -0.2, 2.5);
  const Eigen::Vector2d uv = c.Project(p);
  EXPECT_LT((c.Backproject(uv.x(), uv.y(), p.z()) - p).norm(), 1e-12);
  EXPECT_LT((c.Backproject(uv.x(), uv.y(), 1.0).normalized() - c.Ray(uv.x(), uv.y())).norm(),
            1e-15);
}

TEST(PixelBox, IsHalfOpen) {
  const PixelBox b{10, 20, 30, 25};
  EXPECT_EQ(b.Width(), 20.0);
  EXPECT_EQ(b.Height(), 5.0);
  EXPECT_TRUE(b.Contains({10, 20}));
  EXPECT_TRUE(b.Contains({29.999, 24.999}));
  EXPECT_FALSE(b.Contains({30, 22}));
  EXPECT_FALSE(b.Contains({15, 25}));
  EXPECT_FALSE(b.Contains({9.999, 22}));
}

TEST(CameraInfo, RayThroughPrincipalPointIsTheOpticalAxis) {
  EXPECT_LT((Camera().Ray(32.0, 24.0) - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
}

TEST(CameraInfo, RayHandlesSkew) {
  CameraInfo c = Camera();
  c.k[1] = 3.0;
  const Eigen::Vector3d p(-0.4, 0.5, 1.5);
  const Eigen::Vector2d uv = c.Project(p);
  EXPECT_LT((c.Ray(uv.x(), uv.y()) - p.normalized()).norm(), 1e-12);
}

TEST(CameraInfo, InvalidFieldsAreNamed) {
  struct Case {
    const char* field;
    void (*mutate)(CameraInfo*);
  };
  const Case cases[] = {
      {"width", [](CameraInfo* c) { c->width = 0; }},
      {"height", [](CameraInfo* c) { c->height = CameraInfo::kMaxImageSide + 1; }},
      {"binning_x", [](CameraInfo* c) { c->binning_x = 4000000000u; }},
      {"k[0] (fx)", [](CameraInfo* c) { c->k[0] = 0.0; }},
      {"k[4] (fy)", [](CameraInfo* c) { c->k[4] = -1.0; }},
      {"k[2]", [](CameraInfo* c) { c->k[2] = std::numeric_limits<double>::infinity(); }},
      {"k:", [](CameraInfo* c) { c->k[8] = 2.0; }},
      {"p[0] (fx')", [](CameraInfo* c) { c->p[0] = 0.0; }},
      {"p:", [](CameraInfo* c) { c->p[10] = 0.0; }},
      {"r:", [](CameraInfo* c) { c->r[0] = 2.0; }},
      {"distortion_model", [](CameraInfo* c) { c->distortion_model = "fisheye9"; }},
      {"d:", [](CameraInfo* c) { c->d.resize(3); }},
      {"d[1]", [](CameraInfo* c) { c->d[1] = std::numeric_limits<double>::quiet_NaN(); }},
      {"T_robot_camera.t", [](CameraInfo* c) { c->T_robot_camera.t.x() = std::nan(""); }},
      {"T_robot_camera.R", [](CameraInfo* c) { c->T_robot_camera.R(0, 1) = 0.1; }},
  };
  for (const Case& k : cases) {
    CameraInfo c = Camera();
    k.mutate(&c);
    const std::string why = WhyInvalid(c);
    EXPECT_EQ(why.rfind(k.field, 0), 0u) << k.field << " -> " << why;
  }
}

TEST(CameraInfo, ReflectionIsNotARotation) {
  CameraInfo c = Camera();
  c.T_robot_camera.R = Eigen::Vector3d(1, 1, -1).asDiagonal();
  EXPECT_EQ(WhyInvalid(c).rfind("T_robot_camera.R", 0), 0u);
}

TEST(CameraInfo, DistortionIsReportedAndModelsHaveTheirSizes) {
  CameraInfo c = Camera();
  c.d[0] = -0.1;
  EXPECT_TRUE(c.HasDistortion());
  EXPECT_TRUE(c.IsValid(nullptr));
  c.distortion_model = "equidistant";
  c.d = {0.1, 0, 0, 0};
  EXPECT_TRUE(c.IsValid(nullptr));
  c.distortion_model = "";
  c.d.clear();
  EXPECT_TRUE(c.IsValid(nullptr));
}

}  // namespace
}  // namespace rendezvous
