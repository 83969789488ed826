#include "rendezvous/map_export/octomap_builder.h"

#include <octomap/OcTree.h>

#include <cmath>
#include <fstream>
#include <utility>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::map_export {

bool OctomapParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  // Voxel keys are 16 bits per axis: the map spans +-32768 leaves around the origin.
  if (!(resolution_m > 0 && std::isfinite(resolution_m))) return fail("resolution_m must be > 0");
  if (!(max_range_m >= 0 && std::isfinite(max_range_m))) return fail("max_range_m must be >= 0");
  if (!(prob_hit > 0.5 && prob_hit < 1)) return fail("prob_hit must be in (0.5, 1)");
  if (!(prob_miss > 0 && prob_miss < 0.5)) return fail("prob_miss must be in (0, 0.5)");
  if (!(clamping_min > 0 && clamping_min < 1)) return fail("clamping_min must be in (0, 1)");
  if (!(clamping_max > 0 && clamping_max < 1)) return fail("clamping_max must be in (0, 1)");
  if (!(occupancy_threshold > clamping_min && occupancy_threshold < clamping_max)) {
    return fail("occupancy_threshold must be in (clamping_min, clamping_max)");
  }
  return true;
}

OctomapParams OctomapParams::FromParams(const ParamNode& n) {
  n.RequireOnlyKeys({"resolution_m", "max_range_m", "prob_hit", "prob_miss", "clamping_min",
                     "clamping_max", "occupancy_threshold", "discretize"});
  OctomapParams p;
  p.resolution_m = n.GetDouble("resolution_m", p.resolution_m);
  p.max_range_m = n.GetDouble("max_range_m", p.max_range_m);
  p.prob_hit = n.GetDouble("prob_hit", p.prob_hit);
  p.prob_miss = n.GetDouble("prob_miss", p.prob_miss);
  p.clamping_min = n.GetDouble("clamping_min", p.clamping_min);
  p.clamping_max = n.GetDouble("clamping_max", p.clamping_max);
  p.occupancy_threshold = n.GetDouble("occupancy_threshold", p.occupancy_threshold);
  p.discretize = n.GetBool("discretize", p.discretize);
  std::string why;
  if (!p.IsValid(&why)) throw ConfigError(n.Where(), why);
  return p;
}

struct OctomapBuilder::Impl {
  explicit Impl(const OctomapParams& p) : tree(p.resolution_m) { Configure(p); }
  void Configure(const OctomapParams& p) {
    tree.setProbHit(p.prob_hit);
    tree.setProbMiss(p.prob_miss);
    tree.setClampingThresMin(p.clamping_min);
    tree.setClampingThresMax(p.clamping_max);
    tree.setOccupancyThres(p.occupancy_threshold);
  }
  octomap::OcTree tree;
  octomap::Pointcloud scratch;  // world-frame points of the cloud being inserted
};

namespace {
void CheckParams(const OctomapParams& params) {
  std::string why;
  if (!params.IsValid(&why)) throw ConfigError("octomap", why);
}
}  // namespace

OctomapBuilder::OctomapBuilder(const OctomapParams& params) : params_(params) {
  CheckParams(params_);
  impl_ = std::make_unique<Impl>(params_);
}

OctomapBuilder::~OctomapBuilder() = default;
OctomapBuilder::OctomapBuilder(OctomapBuilder&&) noexcept = default;
OctomapBuilder& OctomapBuilder::operator=(OctomapBuilder&&) noexcept = default;

OctomapBuilder OctomapBuilder::ReadOctomap(const std::string& path, OctomapParams params) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot open octomap " + path);
  OctomapBuilder builder(params);
  // readBinary checks the "# Octomap OcTree binary file" header, then takes the file's
  // resolution; it reports failures on std::cerr and returns false.
  if (!builder.impl_->tree.readBinary(in)) {
    throw ParseError(path, 0, "not an OctoMap binary tree (.bt) or truncated");
  }
  builder.params_.resolution_m = builder.impl_->tree.getResolution();
  return builder;
}

namespace {
template <typename Vec>
void Insert(const std::vector<Vec>& points_sensor, const Pose3& T_world_sensor,
            const OctomapParams& params, octomap::OcTree* tree, octomap::Pointcloud* scratch,
            std::size_t* inserted, std::size_t* skipped) {
  scratch->clear();
  scratch->reserve(points_sensor.size());
  const Eigen::Matrix3d& R = T_world_sensor.R;
  const Eigen::Vector3d& t = T_world_sensor.t;
  for (const Vec& p : points_sensor) {
    if (!p.allFinite()) {
      ++*skipped;
      continue;
    }
    const Eigen::Vector3d p_world = R * p.template cast<double>() + t;
    scratch->push_back(static_cast<float>(p_world.x()), static_cast<float>(p_world.y()),
                       static_cast<float>(p_world.z()));
  }
  *inserted += scratch->size();
  const octomap::point3d origin(static_cast<float>(t.x()), static_cast<float>(t.y()),
                                static_cast<float>(t.z()));
  const double max_range = params.max_range_m > 0 ? params.max_range_m : -1.0;
  tree->insertPointCloud(*scratch, origin, max_range, /*lazy_eval=*/false, params.discretize);
}
}  // namespace

void OctomapBuilder::InsertCloud(const std::vector<Eigen::Vector3f>& points_sensor,
                                 const Pose3& T_world_sensor) {
  Insert(points_sensor, T_world_sensor, params_, &impl_->tree, &impl_->scratch, &points_inserted_,
         &points_skipped_);
  ++clouds_inserted_;
}

void OctomapBuilder::InsertCloud(const std::vector<Eigen::Vector3d>& points_sensor,
                                 const Pose3& T_world_sensor) {
  Insert(points_sensor, T_world_sensor, params_, &impl_->tree, &impl_->scratch, &points_inserted_,
         &points_skipped_);
  ++clouds_inserted_;
}

Occupancy OctomapBuilder::Query(const Eigen::Vector3d& p_world) const {
  const octomap::OcTreeNode* node = impl_->tree.search(p_world.x(), p_world.y(), p_world.z());
  if (node == nullptr) return Occupancy::kUnknown;
  return impl_->tree.isNodeOccupied(node) ? Occupancy::kOccupied : Occupancy::kFree;
}

OctomapStats OctomapBuilder::Stats() const {
  const octomap::OcTree& tree = impl_->tree;
  OctomapStats s;
  s.resolution_m = tree.getResolution();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const double size = it.getSize();
    if (tree.isNodeOccupied(*it)) {
      ++s.occupied_leaves;
      s.occupied_volume_m3 += size * size * size;
    } else {
      ++s.free_leaves;
      s.free_volume_m3 += size * size * size;
    }
  }
  s.memory_bytes = tree.memoryUsage();
  s.clouds_inserted = clouds_inserted_;
  s.points_inserted = points_inserted_;
  s.points_skipped = points_skipped_;
  if (tree.size() > 0) {
    double x0, y0, z0, x1, y1, z1;
    tree.getMetricMin(x0, y0, z0);
    tree.getMetricMax(x1, y1, z1);
    s.min_m = Eigen::Vector3d(x0, y0, z0);
    s.max_m = Eigen::Vector3d(x1, y1, z1);
  }
  return s;
}

void OctomapBuilder::WriteOctomap(const std::string& path) const {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw IoError("cannot write octomap " + path);
  // writeBinaryConst stores each node's maximum-likelihood state without first clamping the
  // tree (writeBinary would call toMaxLikelihood() on our live map).
  if (!impl_->tree.writeBinaryConst(out) || !out.flush()) {
    throw IoError("error while writing octomap " + path);
  }
}

}  // namespace rendezvous::map_export
