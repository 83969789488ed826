// One robot's exportable map (see robot_map.h).
#include "rendezvous/map_export/robot_map.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "rendezvous/cloud_exchange/voxel_filter.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/so3.h"
#include "rendezvous/interfaces/union_find.h"
#include "rendezvous/map_export/trajectory_export.h"

namespace rendezvous::map_export {

bool RobotMapParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(resolution_m > 0 && std::isfinite(resolution_m))) return fail("resolution_m must be > 0");
  if (!(max_range_m >= 0 && std::isfinite(max_range_m)))
    return fail("max_range_m must be >= 0 (0: no limit)");
  if (max_points_per_keyframe < 1) return fail("max_points_per_keyframe must be >= 1");
  return true;
}

RobotMapParams RobotMapParams::FromParams(const ParamNode& n) {
  RobotMapParams p;
  p.resolution_m = n.GetDouble("resolution_m", p.resolution_m);
  p.max_range_m = n.GetDouble("max_range_m", p.max_range_m);
  p.max_points_per_keyframe =
      static_cast<int>(n.GetInt("max_points_per_keyframe", p.max_points_per_keyframe));
  std::string why;
  if (!p.IsValid(&why)) {
    const std::string field = why.substr(0, why.find(' '));
    throw ConfigError(n.Where(field), why.substr(why.find(' ') + 1));
  }
  return p;
}

OctomapParams RobotMapParams::Octomap() const {
  OctomapParams o;
  o.resolution_m = resolution_m;
  o.max_range_m = max_range_m;
  o.discretize = true;  // clouds are voxel-filtered at the leaf size already
  return o;
}

RobotMap::RobotMap(uint32_t robot, std::vector<std::string> class_names,
                   const RobotMapParams& params)
    : robot_(robot), class_names_(std::move(class_names)), params_(params) {
  std::string why;
  if (!params_.IsValid(&why)) throw ConfigError("map_export", why);
}

void RobotMap::SetCameraExtrinsics(const Pose3& T_robot_camera) {
  if (!T_robot_camera.t.allFinite() || !T_robot_camera.R.allFinite()) {
    throw Error("robot " + std::to_string(robot_) +
                ": camera extrinsics: non-finite T_robot_camera");
  }
  T_robot_camera_ = T_robot_camera;
}

void RobotMap::AddCloud(uint64_t keyframe, double stamp_s,
                        const std::vector<Eigen::Vector3f>& points) {
  const std::string where =
      "robot " + std::to_string(robot_) + " cloud of keyframe " + std::to_string(keyframe);
  if (clouds_.count(keyframe))
    throw Error(where + ": duplicate (the keyframe already has a cloud)");
  if (!std::isfinite(stamp_s)) throw Error(where + ": stamp is not finite");
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite())
      throw Error(where + ": point " + std::to_string(i) + " is not finite");
  }
  Cloud c;
  c.stamp_s = stamp_s;
  c.points = cloud_exchange::VoxelFilter(points, params_.resolution_m);
  const size_t max = static_cast<size_t>(params_.max_points_per_keyframe);
  if (c.points.size() > max) {
    std::vector<Eigen::Vector3f> kept(max);
    for (size_t i = 0; i < max; ++i) kept[i] = c.points[i * c.points.size() / max];
    c.points = std::move(kept);
  }
  clouds_[keyframe] = std::move(c);
}

void RobotMap::SetLocalGraph(const PoseGraph& graph) {
  std::map<Key, Pose3> own;
  std::vector<RelativePoseFactor> constraints;
  for (size_t i = 0; i < graph.NumVariables(); ++i) {
    const Key& k = graph.KeyAt(i);
    if (k.robot_id != robot_) continue;
    const Pose3& T = graph.Estimate(i);
    if (!T.t.allFinite() || !T.R.allFinite()) {
      throw Error("robot " + std::to_string(robot_) + " local graph: variable " + k.ToString() +
                  ": non-finite estimate");
    }
    own[k] = T;
  }
  for (const auto& f : graph.factors()) {
    if (f.IsInterRobot() && f.from.kind == KeyKind::kObject && f.to.kind == KeyKind::kObject)
      constraints.push_back(f);
  }
  T_odom_own_ = std::move(own);
  constraints_ = std::move(constraints);
}

void RobotMap::SetTeamEstimate(const TeamEstimate& e) {
  const std::string where =
      "robot " + std::to_string(robot_) + " team estimate of run " + std::to_string(e.run);
  if (!std::count(e.team.begin(), e.team.end(), robot_))
    throw Error(where + ": team does not hold robot " + std::to_string(robot_));
  if (!std::is_sorted(e.team.begin(), e.team.end())) throw Error(where + ": team is not ascending");
  for (const auto& [k, T] : e.T_team_variable) {
    if (k.robot_id != robot_)
      throw Error(where + ": variable " + k.ToString() + " is not robot " + std::to_string(robot_) +
                  "'s");
    if (!T.t.allFinite() || !T.R.allFinite())
      throw Error(where + ": variable " + k.ToString() + ": non-finite pose");
  }
  team_ = e;
}

void RobotMap::CheckObjects(const std::vector<ObjectEstimate>& objects, uint32_t owner,
                            const std::string& what) const {
  std::set<Key> ids;
  for (size_t i = 0; i < objects.size(); ++i) {
    const ObjectEstimate& o = objects[i];
    const std::string where = what + ": objects[" + std::to_string(i) + "]";
    if (o.id.kind != KeyKind::kObject)
      throw Error(where + ".id: " + o.id.ToString() + " is not an object key");
    if (o.id.robot_id != owner)
      throw Error(where + ".id: " + o.id.ToString() + " is not robot " + std::to_string(owner) +
                  "'s");
    if (!ids.insert(o.id).second) throw Error(where + ".id: " + o.id.ToString() + " repeated");
    if (o.class_id >= class_names_.size()) {
      throw Error(where + ".class_id: unknown class " + std::to_string(o.class_id) +
                  " (the catalogue has " + std::to_string(class_names_.size()) + ")");
    }
    if (!o.T_odom_object.t.allFinite() || !o.T_odom_object.R.allFinite())
      throw Error(where + ".pose: non-finite");
    if (!o.extent_m.allFinite() || (o.extent_m.array() < 0).any())
      throw Error(where + ".extent: not finite and >= 0");
    if (!o.covariance.allFinite()) throw Error(where + ".covariance: non-finite");
  }
}

void RobotMap::SetOwnObjects(const std::vector<ObjectEstimate>& objects) {
  CheckObjects(objects, robot_, "robot " + std::to_string(robot_) + " own objects");
  own_objects_ = objects;
}

void RobotMap::SetReceivedObjects(uint32_t from, const std::vector<ObjectEstimate>& objects) {
  const std::string what =
      "robot " + std::to_string(robot_) + " objects received from robot " + std::to_string(from);
  if (from == robot_) throw Error(what + ": a robot does not receive its own list");
  CheckObjects(objects, from, what);
  received_[from] = objects;
}

Pose3 RobotMap::OwnToMap(const Key& key, const Pose3& T_odom) const {
  if (!team_ || team_->T_team_variable.empty()) return T_odom;
  if (auto it = team_->T_team_variable.find(key); it != team_->T_team_variable.end())
    return it->second;
  // Carried by odometry from the last team-estimated keyframe (before `key` for a keyframe).
  const Key* anchor = nullptr;
  for (const auto& [k, T] : team_->T_team_variable) {
    if (k.kind != KeyKind::kPose || !T_odom_own_.count(k)) continue;
    if (!anchor || key.kind == KeyKind::kObject || k.index <= key.index) anchor = &k;
  }
  if (!anchor) return T_odom;  // the run held none of our keyframes that the graph has now
  return team_->T_team_variable.at(*anchor) * T_odom_own_.at(*anchor).Inverse() * T_odom;
}

std::map<uint64_t, Pose3> RobotMap::KeyframePoses() const {
  std::map<uint64_t, Pose3> out;
  for (const auto& [k, T] : T_odom_own_) {
    if (k.kind == KeyKind::kPose) out[k.index] = OwnToMap(k, T);
  }
  return out;
}

namespace {

// The covariance of T_odom_object carried into a frame rotated by R_map_odom: the translation
// block rotates (left perturbation), the rotation block is in the object frame (unchanged).
Matrix6 RotateCovariance(const Matrix6& c, const Eigen::Matrix3d& R) {
  Matrix6 J = Matrix6::Identity();
  J.topLeftCorner<3, 3>() = R;
  return J * c * J.transpose();
}

}  // namespace

std::vector<MapObject> RobotMap::Objects() const {
  struct Member {
    const ObjectEstimate* object;
    std::optional<Pose3> T_map;  // placed, or not (a robot we hold no constraint with)
  };
  std::vector<Member> members;
  std::map<Key, size_t> slot;
  for (const auto& o : own_objects_) {
    auto it = T_odom_own_.find(o.id);
    slot[o.id] = members.size();
    members.push_back({&o, OwnToMap(o.id, it != T_odom_own_.end() ? it->second : o.T_odom_object)});
  }
  // T_map_odomj of each robot we hold constraints with. From three pairs on: the rigid fit of
  // their objects' positions onto ours (orientations of symmetric objects say little); with
  // fewer, the chain T_map_a T_a_b inv(T_odomj_b) averaged over the pairs.
  struct Pairs {
    std::vector<Eigen::Vector3d> theirs, ours;
    std::vector<Pose3> chains;
  };
  std::map<uint32_t, Pairs> pairs;
  std::map<Key, const ObjectEstimate*> theirs;
  for (const auto& [from, list] : received_) {
    for (const auto& o : list) theirs[o.id] = &o;
  }
  for (const auto& f : constraints_) {
    const bool mine_first = f.from.robot_id == robot_;
    const Key& a = mine_first ? f.from : f.to;
    const Key& b = mine_first ? f.to : f.from;
    if (a.robot_id != robot_ || !slot.count(a) || !theirs.count(b)) continue;
    const Pose3 T_map_b =
        *members[slot.at(a)].T_map * (mine_first ? f.T_from_to : f.T_from_to.Inverse());
    Pairs& x = pairs[b.robot_id];
    x.theirs.push_back(theirs.at(b)->T_odom_object.t);
    x.ours.push_back(T_map_b.t);
    x.chains.push_back(T_map_b * theirs.at(b)->T_odom_object.Inverse());
  }
  std::map<uint32_t, Pose3> T_map_odom;
  for (const auto& [r, x] : pairs) {
    if (x.chains.size() >= 3) {
      T_map_odom[r] = se3::FitRigid(x.theirs, x.ours).T_q_p;
      continue;
    }
    Eigen::Matrix3d R = Eigen::Matrix3d::Zero();
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    for (const auto& T : x.chains) {
      R += T.R;
      t += T.t;
    }
    T_map_odom[r] = Pose3(so3::Project(R), t / static_cast<double>(x.chains.size()));
  }
  for (const auto& [from, list] : received_) {
    for (const auto& o : list) {
      slot[o.id] = members.size();
      auto f = T_map_odom.find(from);
      members.push_back({&o, f != T_map_odom.end()
                                 ? std::optional<Pose3>(f->second * o.T_odom_object)
                                 : std::nullopt});
    }
  }
  // One object per group of constraint-joined objects (union-find).
  UnionFind joined(members.size());
  for (const auto& f : constraints_) {
    auto a = slot.find(f.from), b = slot.find(f.to);
    if (a != slot.end() && b != slot.end()) joined.Union(a->second, b->second);
  }
  std::vector<MapObject> out;
  for (const std::vector<size_t>& group : joined.Groups()) {
    const Member* lead = nullptr;  // an own member if any, else the first placed one
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    int placed = 0;
    std::set<uint32_t> by;
    Key id = members[group.front()].object->id;
    for (size_t m : group) {
      const Member& x = members[m];
      id = std::min(id, x.object->id);
      by.insert(x.object->id.robot_id);
      if (!x.T_map) continue;
      mean += x.T_map->t;
      ++placed;
      if (!lead || (x.object->id.robot_id == robot_ && lead->object->id.robot_id != robot_))
        lead = &x;
    }
    if (!lead) continue;  // nothing of it can be placed in our frame
    MapObject mo;
    mo.id = id;
    mo.class_name = class_names_[lead->object->class_id];
    mo.extent_m = lead->object->extent_m;
    mo.T_world_object = Pose3(lead->T_map->R, mean / placed);
    mo.covariance = RotateCovariance(lead->object->covariance,
                                     lead->T_map->R * lead->object->T_odom_object.R.transpose());
    mo.observed_by.assign(by.begin(), by.end());
    out.push_back(mo);
  }
  std::sort(out.begin(), out.end(),
            [](const MapObject& a, const MapObject& b) { return a.id < b.id; });
  return out;
}

OctomapBuilder RobotMap::BuildOctomap() const {
  OctomapBuilder octo(params_.Octomap());
  if (!T_robot_camera_) return octo;
  const auto poses = KeyframePoses();
  for (const auto& [k, c] : clouds_) {
    auto p = poses.find(k);
    if (p != poses.end()) octo.InsertCloud(c.points, p->second * *T_robot_camera_);
  }
  return octo;
}

ExportResult RobotMap::Write(const std::string& dir) const {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError("cannot create " + dir + ": " + ec.message());
  ExportResult r;
  const OctomapBuilder octo = BuildOctomap();
  octo.WriteOctomap(dir + "/map.bt");
  r.octomap = octo.Stats();
  const auto objects = Objects();
  WriteObjectMapJson(objects, dir + "/objects.json");
  WriteObjectsPly(objects, dir + "/objects.ply");
  r.objects = objects.size();
  PoseGraph trajectory;
  for (const auto& [k, T] : KeyframePoses()) trajectory.AddVariable(Key::Pose(robot_, k), T);
  WriteRobotTum(trajectory, robot_, dir + "/map_trajectory.tum", [&](const Key& k) {
    auto c = clouds_.find(k.index);
    return c != clouds_.end() ? c->second.stamp_s : static_cast<double>(k.index);
  });
  r.files = {dir + "/map.bt", dir + "/objects.json", dir + "/objects.ply",
             dir + "/map_trajectory.tum"};
  return r;
}

MapFrame RobotMap::Frame() const {
  MapFrame f;
  f.anchor = robot_;
  if (team_) {
    f.team = true;
    f.run = team_->run;
    f.members = team_->team;
    f.anchor = team_->team.front();
  }
  return f;
}

RobotMapStats RobotMap::Stats() const {
  RobotMapStats s;
  const auto poses = KeyframePoses();
  s.keyframes_posed = poses.size();
  if (team_) {
    for (const auto& [k, T] : team_->T_team_variable) s.keyframes_team += k.kind == KeyKind::kPose;
  }
  s.clouds = clouds_.size();
  for (const auto& [k, c] : clouds_) {
    s.points_stored += c.points.size();
    s.clouds_waiting += !poses.count(k) || !T_robot_camera_;
  }
  s.own_objects = own_objects_.size();
  std::set<uint32_t> placed;
  for (const auto& f : constraints_) {
    placed.insert(f.from.robot_id);
    placed.insert(f.to.robot_id);
  }
  for (const auto& [from, list] : received_) {
    s.received_objects += list.size();
    if (!placed.count(from)) s.unplaced_objects += list.size();
  }
  return s;
}

}  // namespace rendezvous::map_export
