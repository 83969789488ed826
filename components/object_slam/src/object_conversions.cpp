#include "object_conversions.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::object_slam {
namespace {

void PutPose(const Pose3& T, msg::dds_::Pose_* out) {
  const Eigen::Quaterniond q(T.R);
  out->position({T.t.x(), T.t.y(), T.t.z()});
  out->quaternion({q.x(), q.y(), q.z(), q.w()});
}

Pose3 GetPose(const msg::dds_::Pose_& p, const std::string& where) {
  for (double v : p.position()) {
    if (!std::isfinite(v)) throw Error(where + ".position: non-finite value");
  }
  const auto& q = p.quaternion();
  const Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
  if (!std::isfinite(quat.norm()) || std::abs(quat.norm() - 1.0) > 1e-6) {
    throw Error(where + ".quaternion: norm " + std::to_string(quat.norm()) + " is not 1");
  }
  return Pose3::FromQuaternion(quat, Eigen::Vector3d(p.position()[0], p.position()[1], p.position()[2]));
}

template <size_t N>
void PutUpper(const Matrix6& m, std::array<double, N>* out) {
  size_t k = 0;
  for (int i = 0; i < 6; ++i) {
    for (int j = i; j < 6; ++j) (*out)[k++] = m(i, j);
  }
}

Matrix6 GetUpper(const std::array<double, 21>& a, const std::string& where) {
  Matrix6 m;
  size_t k = 0;
  for (int i = 0; i < 6; ++i) {
    for (int j = i; j < 6; ++j) {
      if (!std::isfinite(a[k])) throw Error(where + ": non-finite value");
      m(i, j) = m(j, i) = a[k++];
    }
  }
  if (Eigen::LLT<Matrix6>(m).info() != Eigen::Success) throw Error(where + ": not positive definite");
  return m;
}

}  // namespace

msg::dds_::ObjectMapUpdate_ ToIdl(uint32_t robot, const std::vector<SharedObject>& objects) {
  msg::dds_::ObjectMapUpdate_ out;
  out.robot_id(robot);
  for (const auto& o : objects) {
    msg::dds_::MapObject_ m;
    msg::dds_::KeyRef_ id;
    id.robot_id(robot);
    id.index(o.index);
    m.id(id);
    m.class_id(o.class_id);
    PutPose(o.T_odom_object, &m.pose());
    m.extent({o.extent.x(), o.extent.y(), o.extent.z()});
    PutUpper(o.covariance, &m.covariance());
    out.objects().push_back(m);
  }
  return out;
}

std::vector<SharedObject> FromIdl(const msg::dds_::ObjectMapUpdate_& m, size_t num_classes) {
  std::vector<SharedObject> out;
  const std::string from = "ObjectMapUpdate_ from robot " + std::to_string(m.robot_id());
  for (size_t i = 0; i < m.objects().size(); ++i) {
    const auto& o = m.objects()[i];
    const std::string where = from + ": objects[" + std::to_string(i) + "]";
    if (o.id().robot_id() != m.robot_id()) throw Error(where + ".id.robot_id: not the sender");
    if (o.class_id() >= num_classes) throw Error(where + ".class_id: unknown class " + std::to_string(o.class_id()));
    SharedObject s;
    s.index = o.id().index();
    s.class_id = o.class_id();
    s.T_odom_object = GetPose(o.pose(), where + ".pose");
    for (int k = 0; k < 3; ++k) {
      if (!(o.extent()[k] >= 0) || !std::isfinite(o.extent()[k])) throw Error(where + ".extent: invalid");
      s.extent[k] = o.extent()[k];
    }
    s.covariance = GetUpper(o.covariance(), where + ".covariance");
    out.push_back(s);
  }
  return out;
}

msg::dds_::LoopClosures_ ToIdl(uint32_t robot, uint32_t to_robot, const std::vector<RelativePoseFactor>& factors) {
  msg::dds_::LoopClosures_ out;
  out.robot_id(robot);
  out.to_robot(to_robot);
  for (const auto& f : factors) {
    msg::dds_::CondensedFactor_ c;
    c.from_key().robot_id(f.from.robot_id);
    c.from_key().index(f.from.index);
    c.to_key().robot_id(f.to.robot_id);
    c.to_key().index(f.to.index);
    PutPose(f.T_from_to, &c.mean());
    PutUpper(f.information, &c.information());
    out.factors().push_back(c);
  }
  return out;
}

std::vector<RelativePoseFactor> FromIdl(const msg::dds_::LoopClosures_& m) {
  std::vector<RelativePoseFactor> out;
  const std::string from = "LoopClosures_ from robot " + std::to_string(m.robot_id());
  for (size_t i = 0; i < m.factors().size(); ++i) {
    const auto& c = m.factors()[i];
    const std::string where = from + ": factors[" + std::to_string(i) + "]";
    if (c.from_key().robot_id() != m.robot_id() || c.to_key().robot_id() != m.to_robot()) {
      throw Error(where + ": keys must join robot " + std::to_string(m.robot_id()) + " to robot " +
                  std::to_string(m.to_robot()));
    }
    RelativePoseFactor f;
    f.from = Key::Object(c.from_key().robot_id(), c.from_key().index());
    f.to = Key::Object(c.to_key().robot_id(), c.to_key().index());
    f.T_from_to = GetPose(c.mean(), where + ".mean");
    f.information = GetUpper(c.information(), where + ".information");
    f.ComputeIsotropicWeights();
    out.push_back(f);
  }
  return out;
}

}  // namespace rendezvous::object_slam
