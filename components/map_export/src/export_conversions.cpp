#include "export_conversions.h"

#include "rendezvous/idl/common_conversions.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::map_export {

std::vector<Eigen::Vector3f> CloudFromIdl(const msg::dds_::PointCloud_& m) {
  const auto& xyz = m.xyz();
  if (xyz.size() % 3 != 0) {
    throw Error("PointCloud_ " + std::to_string(m.keyframe()) + ": xyz has " +
                std::to_string(xyz.size()) + " floats, not 3 per point");
  }
  std::vector<Eigen::Vector3f> pts(xyz.size() / 3);
  for (size_t i = 0; i < pts.size(); ++i)
    pts[i] = Eigen::Vector3f(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  return pts;
}

std::vector<ObjectEstimate> ObjectsFromIdl(const msg::dds_::ObjectMapUpdate_& m,
                                           const std::string& what) {
  std::vector<ObjectEstimate> out;
  for (size_t i = 0; i < m.objects().size(); ++i) {
    const auto& o = m.objects()[i];
    const std::string where = what + " from robot " + std::to_string(m.robot_id()) + ": objects[" +
                              std::to_string(i) + "]";
    ObjectEstimate e;
    e.id = Key::Object(o.id().robot_id(), o.id().index());
    e.class_id = o.class_id();
    e.T_odom_object = idl::CheckedPose(o.pose(), where + ".pose");
    for (int k = 0; k < 3; ++k) e.extent_m[k] = o.extent()[k];
    e.covariance = idl::CheckedUpperTriangle(o.covariance(), where + ".covariance",
                                             /*require_positive_definite=*/true);
    out.push_back(e);
  }
  return out;
}

TeamEstimate TeamEstimateFromIdl(const msg::dds_::TeamEstimate_& m) {
  const std::string where = "TeamEstimate_ of run " + std::to_string(m.run());
  TeamEstimate e;
  e.run = m.run();
  e.team = m.team();
  if (e.team.empty()) throw Error(where + ": team is empty");
  for (size_t i = 0; i < m.variables().size(); ++i) {
    const auto& v = m.variables()[i];
    const Key k = v.key().is_object() ? Key::Object(v.key().robot_id(), v.key().index())
                                      : Key::Pose(v.key().robot_id(), v.key().index());
    e.T_team_variable[k] =
        idl::CheckedPose(v.estimate(), where + ": variables[" + std::to_string(i) + "].estimate");
  }
  return e;
}

msg::dds_::ExportReply_ ToIdl(uint32_t robot, uint32_t request, uint64_t stamp_ns,
                              const ExportResult* result, const std::string& message) {
  msg::dds_::ExportReply_ r;
  r.robot_id(robot);
  r.request(request);
  r.stamp_ns(stamp_ns);
  r.ok(result != nullptr);
  r.message(message);
  if (result) r.files(result->files);
  return r;
}

}  // namespace rendezvous::map_export
