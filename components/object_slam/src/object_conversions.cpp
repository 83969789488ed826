#include "object_conversions.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>

#include "rendezvous/idl/common_conversions.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::object_slam {
namespace {

using idl::CheckedPose;
using idl::PutPose;

Matrix6 GetUpper(const std::array<double, 21>& a, const std::string& where) {
  return idl::CheckedUpperTriangle(a, where, /*require_positive_definite=*/true);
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
    idl::PutUpperTriangle(o.covariance, &m.covariance());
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
    if (o.class_id() >= num_classes)
      throw Error(where + ".class_id: unknown class " + std::to_string(o.class_id()));
    SharedObject s;
    s.index = o.id().index();
    s.class_id = o.class_id();
    s.T_odom_object = CheckedPose(o.pose(), where + ".pose");
    for (int k = 0; k < 3; ++k) {
      if (!(o.extent()[k] >= 0) || !std::isfinite(o.extent()[k]))
        throw Error(where + ".extent: invalid");
      s.extent[k] = o.extent()[k];
    }
    s.covariance = GetUpper(o.covariance(), where + ".covariance");
    out.push_back(s);
  }
  return out;
}

msg::dds_::LoopClosures_ ToIdl(uint32_t robot, uint32_t to_robot,
                               const std::vector<RelativePoseFactor>& factors) {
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
    idl::PutUpperTriangle(f.information, &c.information());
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
    f.T_from_to = CheckedPose(c.mean(), where + ".mean");
    f.information = GetUpper(c.information(), where + ".information");
    f.ComputeIsotropicWeights();
    out.push_back(f);
  }
  return out;
}

}  // namespace rendezvous::object_slam
