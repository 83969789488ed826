#include "object_conversions.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>

#include "rendezvous/idl/common_conversions.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/optimizer/local_map_alignment.h"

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
    c.from_key().kind(static_cast<uint8_t>(f.from.kind));
    c.from_key().index(f.from.index);
    c.to_key().robot_id(f.to.robot_id);
    c.to_key().kind(static_cast<uint8_t>(f.to.kind));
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
    for (const auto* k : {&c.from_key(), &c.to_key()}) {
      if (k->kind() > static_cast<uint8_t>(KeyKind::kObject))
        throw Error(where + ": unknown key kind " + std::to_string(k->kind()));
    }
    RelativePoseFactor f;
    f.from = {static_cast<KeyKind>(c.from_key().kind()), c.from_key().robot_id(),
              c.from_key().index()};
    f.to = {static_cast<KeyKind>(c.to_key().kind()), c.to_key().robot_id(), c.to_key().index()};
    f.T_from_to = CheckedPose(c.mean(), where + ".mean");
    f.information = GetUpper(c.information(), where + ".information");
    f.ComputeIsotropicWeights();
    out.push_back(f);
  }
  return out;
}

msg::dds_::LocalMap_ ToIdl(const LocalMapPart& part) {
  msg::dds_::LocalMap_ out;
  out.robot_id(part.from_robot);
  out.version(part.version);
  out.part(part.part);
  out.parts(part.parts);
  out.stamp_ns(part.stamp_ns);
  for (const auto& n : part.nodes) {
    msg::dds_::LocalMapNode_ m;
    m.index(n.index);
    PutPose(n.T_odom_node, &m.pose());
    idl::PutUpperTriangle(n.covariance, &m.covariance());
    out.nodes().push_back(m);
  }
  for (const auto& o : part.objects) {
    msg::dds_::SensedObject_ m;
    m.node(o.node);
    m.landmark(o.landmark);
    m.class_id(o.class_id);
    PutPose(o.T_node_object, &m.pose());
    idl::PutUpperTriangle(o.information, &m.information());
    out.objects().push_back(m);
  }
  return out;
}

LocalMapPart FromIdl(const msg::dds_::LocalMap_& m, size_t num_classes) {
  const std::string from = "LocalMap_ from robot " + std::to_string(m.robot_id()) + " version " +
                           std::to_string(m.version()) + " part " + std::to_string(m.part());
  LocalMapPart p;
  p.from_robot = m.robot_id();
  p.version = m.version();
  p.part = m.part();
  p.parts = m.parts();
  p.stamp_ns = m.stamp_ns();
  for (size_t i = 0; i < m.nodes().size(); ++i) {
    const auto& n = m.nodes()[i];
    const std::string where = from + ": nodes[" + std::to_string(i) + "]";
    optimizer::LocalMapNode node;
    node.index = n.index();
    node.T_odom_node = CheckedPose(n.pose(), where + ".pose");
    node.covariance = idl::CheckedUpperTriangle(n.covariance(), where + ".covariance", false);
    try {
      optimizer::CheckNodeCovariance(node.covariance, where);
    } catch (const std::exception& e) {
      throw Error(e.what());
    }
    p.nodes.push_back(node);
  }
  for (size_t i = 0; i < m.objects().size(); ++i) {
    const auto& o = m.objects()[i];
    const std::string where = from + ": objects[" + std::to_string(i) + "]";
    if (o.class_id() >= num_classes)
      throw Error(where + ".class_id: unknown class " + std::to_string(o.class_id()));
    SensedObject s;
    s.node = o.node();
    s.landmark = o.landmark();
    s.class_id = o.class_id();
    s.T_node_object = CheckedPose(o.pose(), where + ".pose");
    s.information = GetUpper(o.information(), where + ".information");
    p.objects.push_back(s);
  }
  return p;
}

}  // namespace rendezvous::object_slam
