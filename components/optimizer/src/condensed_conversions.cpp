#include "condensed_conversions.h"

#include <string>

#include "rendezvous/idl/common_conversions.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::optimizer {

namespace {

msg::dds_::NodeRef_ ToKeyRef(const Key& k) {
  msg::dds_::NodeRef_ out;
  out.robot_id(k.robot_id);
  out.kind(static_cast<uint8_t>(k.kind));
  out.index(k.index);
  return out;
}

Key FromKeyRef(const msg::dds_::NodeRef_& k, const std::string& where) {
  if (k.kind() == static_cast<uint8_t>(KeyKind::kPose)) return Key::Pose(k.robot_id(), k.index());
  if (k.kind() == static_cast<uint8_t>(KeyKind::kObject)) {
    return Key::Object(k.robot_id(), k.index());
  }
  throw ValueError(where + ": kind " + std::to_string(k.kind()) +
                   " is neither a pose (0) nor an object (1)");
}

void CheckParts(uint16_t part, uint16_t parts, const std::string& where) {
  if (parts == 0 || part >= parts) {
    throw ValueError(where + ": part " + std::to_string(part) + " of " + std::to_string(parts));
  }
}

}  // namespace

msg::dds_::CondensedGraph_ ToIdl(const CondensedPart& part) {
  msg::dds_::CondensedGraph_ out;
  out.robot_id(part.from_robot);
  out.to_robot(part.to_robot);
  out.version(part.version);
  out.part(part.part);
  out.parts(part.parts);
  out.gauge(ToKeyRef(part.gauge));
  out.factors().reserve(part.factors.size());
  for (const auto& f : part.factors) {
    msg::dds_::CondensedFactor_ c;
    c.from_key(ToKeyRef(f.from));
    c.to_key(ToKeyRef(f.to));
    idl::PutPose(f.T_from_to, &c.mean());
    idl::PutUpperTriangle(f.information, &c.information());
    out.factors().push_back(c);
  }
  return out;
}

CondensedPart FromIdl(const msg::dds_::CondensedGraph_& sample) {
  const std::string where = "CondensedGraph_ from robot " + std::to_string(sample.robot_id());
  CheckParts(sample.part(), sample.parts(), where);
  CondensedPart out;
  out.from_robot = sample.robot_id();
  out.to_robot = sample.to_robot();
  out.version = sample.version();
  out.part = sample.part();
  out.parts = sample.parts();
  out.gauge = FromKeyRef(sample.gauge(), where + " gauge");
  out.factors.reserve(sample.factors().size());
  for (size_t k = 0; k < sample.factors().size(); ++k) {
    const auto& c = sample.factors()[k];
    const std::string fk = where + " factors[" + std::to_string(k) + "]";
    RelativePoseFactor f;
    f.from = FromKeyRef(c.from_key(), fk + ".from_key");
    f.to = FromKeyRef(c.to_key(), fk + ".to_key");
    f.T_from_to = idl::CheckedPose(c.mean(), fk + ".mean");
    f.information = idl::CheckedUpperTriangle(c.information(), fk + ".information", true);
    f.ComputeIsotropicWeights();
    out.factors.push_back(f);
  }
  return out;
}

msg::dds_::MatchedNodes_ ToIdl(const MatchedNodesPart& part) {
  msg::dds_::MatchedNodes_ out;
  out.robot_id(part.from_robot);
  out.to_robot(part.to_robot);
  out.version(part.version);
  out.part(part.part);
  out.parts(part.parts);
  for (const Key& k : part.nodes) {
    (k.kind == KeyKind::kObject ? out.object_indices() : out.pose_indices()).push_back(k.index);
  }
  return out;
}

MatchedNodesPart FromIdl(const msg::dds_::MatchedNodes_& sample) {
  CheckParts(sample.part(), sample.parts(),
             "MatchedNodes_ from robot " + std::to_string(sample.robot_id()));
  MatchedNodesPart out;
  out.from_robot = sample.robot_id();
  out.to_robot = sample.to_robot();
  out.version = sample.version();
  out.part = sample.part();
  out.parts = sample.parts();
  for (uint64_t i : sample.pose_indices()) out.nodes.push_back(Key::Pose(sample.to_robot(), i));
  for (uint64_t i : sample.object_indices()) {
    out.nodes.push_back(Key::Object(sample.to_robot(), i));
  }
  return out;
}

}  // namespace rendezvous::optimizer
