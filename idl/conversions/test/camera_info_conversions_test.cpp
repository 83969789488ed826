// CameraInfo_ samples: the round trip (also through CDR) and what hostile samples are told.
#include "rendezvous/idl/camera_info_conversions.h"

#include <gtest/gtest.h>
#include <rendezvous/msg/camera_infoPubSubTypes.h>

#include <cmath>
#include <functional>
#include <limits>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::idl {
namespace {

using msg::dds_::CameraInfo_;

CameraInfo Camera() {
  const Pose3 T_robot_camera(
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix(),
      Eigen::Vector3d(0.1, 0.0, 0.5));
  CameraInfo c = CameraInfo::Pinhole(64, 48, 55.4, 55.4, 32.0, 24.0, T_robot_camera);
  c.d = {-0.1, 0.01, 0.0, 0.0, 0.001};
  c.frame_id = "robot3/camera_optical";
  return c;
}

std::string ErrorOf(const CameraInfo_& m) {
  try {
    CheckedCameraInfo(m, "CameraInfo_ from robot 3");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

void ExpectSame(const CameraInfo& a, const CameraInfo& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_EQ(a.distortion_model, b.distortion_model);
  EXPECT_EQ(a.d, b.d);
  EXPECT_EQ(a.k, b.k);
  EXPECT_EQ(a.r, b.r);
  EXPECT_EQ(a.p, b.p);
  EXPECT_EQ(a.binning_x, b.binning_x);
  EXPECT_EQ(a.binning_y, b.binning_y);
  EXPECT_EQ(a.frame_id, b.frame_id);
  EXPECT_LT((a.T_robot_camera.R - b.T_robot_camera.R).norm(), 1e-12);
  EXPECT_LT((a.T_robot_camera.t - b.T_robot_camera.t).norm(), 1e-15);
}

TEST(CameraInfoConversion, RoundTrips) {
  const CameraInfo_ m = ToIdl(3, Camera());
  EXPECT_EQ(m.robot_id(), 3u);
  ExpectSame(CheckedCameraInfo(m, "test"), Camera());
}

TEST(CameraInfoConversion, RoundTripsThroughCdr) {
  CameraInfo_ m = ToIdl(3, Camera());
  msg::dds_::CameraInfo_PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&m)());
  ASSERT_TRUE(type.serialize(&m, &payload));
  CameraInfo_ back;
  ASSERT_TRUE(type.deserialize(&payload, &back));
  EXPECT_EQ(back.robot_id(), 3u);
  ExpectSame(CheckedCameraInfo(back, "test"), Camera());
}

TEST(CameraInfoConversion, HostileSamplesNameTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    const char* field;
    std::function<void(CameraInfo_*)> mutate;
  };
  const Case cases[] = {
      {".width:", [](CameraInfo_* m) { m->width(0); }},
      {".height:", [](CameraInfo_* m) { m->height(100001); }},
      {".width:", [](CameraInfo_* m) { m->width(4294967295u); }},
      {".binning_y:", [](CameraInfo_* m) { m->binning_y(200000); }},
      {".k[0] (fx):", [](CameraInfo_* m) { m->k()[0] = 0.0; }},
      {".k[4] (fy):", [](CameraInfo_* m) { m->k()[4] = -55.0; }},
      {".k[2]:", [nan](CameraInfo_* m) { m->k()[2] = nan; }},
      {".p[3]:", [](CameraInfo_* m) { m->p()[3] = std::numeric_limits<double>::infinity(); }},
      {".p[5] (fy'):", [](CameraInfo_* m) { m->p()[5] = 0.0; }},
      {".r:", [](CameraInfo_* m) { m->r()[1] = 0.5; }},
      {".r:",
       [](CameraInfo_* m) {
         m->r({1, 0, 0, 0, 1, 0, 0, 0, -1});
       }},
      {".d[4]:", [nan](CameraInfo_* m) { m->d()[4] = nan; }},
      {".d:", [](CameraInfo_* m) { m->d().resize(3); }},
      {".d:", [](CameraInfo_* m) { m->d().resize(1000000); }},
      {".distortion_model:", [](CameraInfo_* m) { m->distortion_model("kannala"); }},
      {".frame_id:", [](CameraInfo_* m) { m->frame_id(std::string(10000, 'x')); }},
      {".T_robot_camera.position:",
       [nan](CameraInfo_* m) { m->T_robot_camera().position()[1] = nan; }},
      {".T_robot_camera.quaternion:",
       [](CameraInfo_* m) {
         m->T_robot_camera().quaternion({0, 0, 0, 2});
       }},
      {".T_robot_camera.quaternion:",
       [nan](CameraInfo_* m) { m->T_robot_camera().quaternion()[0] = nan; }},
  };
  for (const Case& c : cases) {
    CameraInfo_ m = ToIdl(3, Camera());
    c.mutate(&m);
    const std::string message = ErrorOf(m);
    EXPECT_EQ(message.rfind(std::string("CameraInfo_ from robot 3") + c.field, 0), 0u)
        << c.field << " -> '" << message << "'";
  }
}

}  // namespace
}  // namespace rendezvous::idl
