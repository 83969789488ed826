// Compact object-model descriptors: voxelise, quantise, validate (see model_descriptor.h).
#include "rendezvous/discovery/model_descriptor.h"

#include <algorithm>
#include <cmath>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::discovery {

ModelDescriptor Describe(const ObjectModel& model, const Eigen::Vector3d& up_odom, double voxel_m,
                         std::size_t max_points) {
  if (!(voxel_m > 0)) throw ValueError("Describe: voxel_m must be > 0");
  if (max_points == 0 || max_points > kMaxDescriptorPoints)
    throw ValueError("Describe: max_points must be in [1, " + std::to_string(kMaxDescriptorPoints) +
                     "]");
  ModelDescriptor d;
  d.id = model.id();
  d.T_odom_object = model.T_world_object();
  d.up_odom = up_odom.normalized();
  d.voxel_m = voxel_m;
  d.num_observations = static_cast<uint32_t>(model.num_observations());
  for (int k : model.keyframes())
    if (k >= 0 && (d.keyframes.empty() || d.keyframes.back() != static_cast<uint32_t>(k)))
      d.keyframes.push_back(static_cast<uint32_t>(k));
  if (d.keyframes.size() > kMaxDescriptorKeyframes) d.keyframes.resize(kMaxDescriptorKeyframes);
  const std::vector<Eigen::Vector3f> points = VoxelGridFilter(model.Points(), voxel_m);
  const std::size_t step = (points.size() + max_points - 1) / max_points;
  for (std::size_t i = 0; i < points.size(); i += std::max<std::size_t>(step, 1)) {
    const Eigen::Vector3f mm = points[i] * 1000.f;
    if (!(mm.cwiseAbs().maxCoeff() <= 32767.f)) continue;
    for (int a = 0; a < 3; ++a) d.xyz_mm.push_back(static_cast<int16_t>(std::lround(mm[a])));
  }
  return d;
}

std::vector<Eigen::Vector3f> DescriptorPoints(const ModelDescriptor& d) {
  std::vector<Eigen::Vector3f> out(d.NumPoints());
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = Eigen::Vector3f(d.xyz_mm[3 * i], d.xyz_mm[3 * i + 1], d.xyz_mm[3 * i + 2]) * 1e-3f;
  return out;
}

void Validate(const ModelDescriptor& d) {
  const std::string what = "object model " + std::to_string(d.id) + ": ";
  if (d.xyz_mm.size() % 3 != 0)
    throw MessageError(what + "xyz has " + std::to_string(d.xyz_mm.size()) +
                       " values, not a multiple of 3");
  if (d.NumPoints() > kMaxDescriptorPoints)
    throw MessageError(what + std::to_string(d.NumPoints()) + " points, above the limit " +
                       std::to_string(kMaxDescriptorPoints));
  if (d.keyframes.size() > kMaxDescriptorKeyframes)
    throw MessageError(what + std::to_string(d.keyframes.size()) + " keyframes, above the limit " +
                       std::to_string(kMaxDescriptorKeyframes));
  if (!d.T_odom_object.R.allFinite() || !d.T_odom_object.t.allFinite())
    throw MessageError(what + "non-finite pose");
  const Eigen::Matrix3d RtR = d.T_odom_object.R.transpose() * d.T_odom_object.R;
  if (!RtR.isIdentity(1e-6) || !(d.T_odom_object.R.determinant() > 0))
    throw MessageError(what + "pose rotation is not a rotation");
  if (!d.up_odom.allFinite() || std::abs(d.up_odom.norm() - 1.0) > 1e-6)
    throw MessageError(what + "up is not a unit vector");
  if (!(d.voxel_m > 0 && d.voxel_m <= 1.0)) throw MessageError(what + "voxel_m outside (0, 1] m");
}

std::size_t PayloadBytes(const ModelDescriptor& d) {
  // id, pose (7 doubles), up (3), voxel, observations, two sequence lengths.
  constexpr std::size_t kFixed = 4 + 7 * 8 + 3 * 8 + 8 + 4 + 2 * 4;
  return kFixed + d.xyz_mm.size() * sizeof(int16_t) + d.keyframes.size() * sizeof(uint32_t);
}

}  // namespace rendezvous::discovery
