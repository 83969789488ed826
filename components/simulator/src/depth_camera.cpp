// The depth camera: pinhole rays cast against the floor, the walls and the objects' parts.
#include <cmath>
#include <limits>

#include "object_world_internal.h"

namespace rendezvous::simulator {

RayCaster::RayCaster(const ObjectWorld& world) : world_(world) {
  const CameraInfo& c = world.camera;
  rays_camera_.reserve(static_cast<size_t>(c.width) * c.height);
  for (uint32_t v = 0; v < c.height; ++v) {
    for (uint32_t u = 0; u < c.width; ++u) rays_camera_.push_back(c.Ray(u + 0.5, v + 0.5));
  }
}

void RayCaster::Cast(const Pose3& T_world_camera, std::vector<double>* range,
                     std::vector<uint16_t>* label) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const ObjectWorldParams& p = world_.params;
  const double max_range = p.camera.max_range_m;
  const Eigen::Vector3d o = T_world_camera.t;
  const Eigen::Vector3d forward = T_world_camera.R.col(2);

  // Only objects whose bounding sphere reaches into range and in front can be hit.
  std::vector<Candidate> candidates;
  for (size_t k = 0; k < world_.objects.size(); ++k) {
    const ObjectInstance& obj = world_.objects[k];
    const double radius = 0.5 * obj.extent.norm();
    const Eigen::Vector3d oc = obj.T_world_object.t - o;
    if (oc.norm() > max_range + radius || oc.dot(forward) < -radius) continue;
    const Eigen::Matrix3d R_ow = obj.T_world_object.R.transpose();
    candidates.push_back(
        {k, R_ow, R_ow * (o - obj.T_world_object.t), obj.T_world_object.t, radius});
  }

  range->assign(rays_camera_.size(), -1.0);
  label->assign(rays_camera_.size(), 0);
  for (size_t i = 0; i < rays_camera_.size(); ++i) {
    const Eigen::Vector3d d = T_world_camera.R * rays_camera_[i];
    // The room from inside: floor below, then the nearest wall unless the ray clears its top.
    double best = kInf;
    uint16_t hit = 0;
    if (d.z() < -1e-12) best = -o.z() / d.z();
    double t_wall = kInf;
    if (d.x() > 1e-12) t_wall = std::min(t_wall, (p.room_x_m - o.x()) / d.x());
    if (d.x() < -1e-12) t_wall = std::min(t_wall, -o.x() / d.x());
    if (d.y() > 1e-12) t_wall = std::min(t_wall, (p.room_y_m - o.y()) / d.y());
    if (d.y() < -1e-12) t_wall = std::min(t_wall, -o.y() / d.y());
    if (t_wall < best && o.z() + t_wall * d.z() <= p.wall_height_m) best = t_wall;

    for (const Candidate& c : candidates) {
      const Eigen::Vector3d oc = c.center_world - o;
      const double along = oc.dot(d);
      if (along < -c.radius || oc.squaredNorm() - along * along > c.radius * c.radius) continue;
      const Eigen::Vector3d d_object = c.R_object_world * d;
      const ObjectClass& cls = world_.classes[world_.objects[c.object].class_id];
      for (const Primitive& part : cls.parts) {
        if (auto t =
                IntersectRay(part, c.origin_object, d_object, 0.0, std::min(best, max_range))) {
          if (*t < best) {
            best = *t;
            hit = static_cast<uint16_t>(c.object + 1);
          }
        }
      }
    }
    if (best >= p.camera.min_range_m && best <= max_range) {
      (*range)[i] = best;
      (*label)[i] = hit;
    }
  }
}

}  // namespace rendezvous::simulator
