#include "rendezvous/idl/camera_info_conversions.h"

#include "rendezvous/idl/common_conversions.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::idl {
namespace {

constexpr size_t kMaxDistortionCoefficients = 16;

const std::string& CheckedString(const std::string& s, const std::string& where) {
  if (s.size() > kMaxCameraInfoString) {
    throw Error(where + ": " + std::to_string(s.size()) + " characters, more than " +
                std::to_string(kMaxCameraInfoString));
  }
  return s;
}

}  // namespace

msg::dds_::CameraInfo_ ToIdl(uint32_t robot_id, const CameraInfo& camera) {
  msg::dds_::CameraInfo_ m;
  m.robot_id(robot_id);
  m.height(camera.height);
  m.width(camera.width);
  m.distortion_model(camera.distortion_model);
  m.d(camera.d);
  m.k(camera.k);
  m.r(camera.r);
  m.p(camera.p);
  m.binning_x(camera.binning_x);
  m.binning_y(camera.binning_y);
  m.frame_id(camera.frame_id);
  PutPose(camera.T_robot_camera, &m.T_robot_camera());
  return m;
}

CameraInfo CheckedCameraInfo(const msg::dds_::CameraInfo_& m, const std::string& where) {
  CameraInfo c;
  c.height = m.height();
  c.width = m.width();
  c.distortion_model = CheckedString(m.distortion_model(), where + ".distortion_model");
  if (m.d().size() > kMaxDistortionCoefficients) {
    throw Error(where + ".d: " + std::to_string(m.d().size()) + " coefficients, more than " +
                std::to_string(kMaxDistortionCoefficients));
  }
  c.d = m.d();
  c.k = m.k();
  c.r = m.r();
  c.p = m.p();
  c.binning_x = m.binning_x();
  c.binning_y = m.binning_y();
  c.frame_id = CheckedString(m.frame_id(), where + ".frame_id");
  c.T_robot_camera = CheckedPose(m.T_robot_camera(), where + ".T_robot_camera");
  std::string why;
  if (!c.IsValid(&why)) throw Error(where + "." + why);
  return c;
}

}  // namespace rendezvous::idl
