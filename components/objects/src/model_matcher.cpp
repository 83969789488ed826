// One robot's self-modelled objects and their match with other robots' (see model_matcher.h).
#include "rendezvous/objects/model_matcher.h"

#include <algorithm>
#include <cmath>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::objects {

bool ModelMatcherParams::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(match.min_object_overlap >= 0 && match.min_object_overlap <= 1))
    return fail("min_object_overlap must be in [0, 1]");
  if (!(match.min_score >= 0 && match.min_score <= 1)) return fail("min_score must be in [0, 1]");
  if (!(match.min_ratio >= 1)) return fail("min_ratio must be >= 1");
  if (!(match.align.min_match_overlap >= 0 && match.align.min_match_overlap <= 1))
    return fail("min_match_overlap must be in [0, 1]");
  if (match.object_view_frames < 0) return fail("object_view_frames must be >= 0");
  if (match.yaw_hypotheses < 1) return fail("yaw_hypotheses must be >= 1");
  if (!(scene.radius_m > 0)) return fail("scene_radius_m must be > 0");
  if (!(observation.sigma_t_m > 0) || !(observation.sigma_r_rad > 0))
    return fail("observation_sigma_t_m and observation_sigma_r_rad must be > 0");
  if (share_views < 1) return fail("share_views must be >= 1");
  if (max_objects < 1) return fail("max_objects must be >= 1");
  return true;
}

ModelMatcherParams ModelMatcherParams::FromParams(const ParamNode& n) {
  n.RequireOnlyKeys({"min_object_overlap", "min_score", "min_ratio", "min_match_overlap",
                     "object_view_frames", "yaw_hypotheses", "scene_radius_m", "align_observations",
                     "observation_sigma_t_m", "observation_sigma_r_rad", "share_views",
                     "max_objects"});
  ModelMatcherParams p;
  VerifiedMatchParams& m = p.match;
  m.min_object_overlap = n.GetDouble("min_object_overlap", m.min_object_overlap);
  m.min_score = n.GetDouble("min_score", m.min_score);
  m.min_ratio = n.GetDouble("min_ratio", m.min_ratio);
  m.align.min_match_overlap = n.GetDouble("min_match_overlap", m.align.min_match_overlap);
  m.object_view_frames = static_cast<int>(n.GetInt("object_view_frames", m.object_view_frames));
  m.yaw_hypotheses = static_cast<int>(n.GetInt("yaw_hypotheses", m.yaw_hypotheses));
  p.scene.radius_m = n.GetDouble("scene_radius_m", p.scene.radius_m);
  p.observation.align = n.GetBool("align_observations", p.observation.align);
  p.observation.sigma_t_m = n.GetDouble("observation_sigma_t_m", p.observation.sigma_t_m);
  p.observation.sigma_r_rad = n.GetDouble("observation_sigma_r_rad", p.observation.sigma_r_rad);
  p.share_views = static_cast<int>(n.GetInt("share_views", p.share_views));
  p.max_objects = static_cast<int>(n.GetInt("max_objects", p.max_objects));
  std::string why;
  if (!p.IsValid(&why)) {
    const std::string field = why.substr(0, why.find(' '));
    throw ConfigError(n.Where(n.Has(field) ? field : ""), why);
  }
  return p;
}

ModelMatcher::ModelMatcher(uint32_t robot, ModelMatcherParams params)
    : robot_(robot), params_(std::move(params)) {
  std::string why;
  if (!params_.IsValid(&why)) throw ConfigError(why.substr(0, why.find(' ')), why);
}

void ModelMatcher::AddKeyframe(uint64_t index, const Pose3& T_odom_keyframe,
                               const Pose3& T_prev_this, const Matrix6& information) {
  if (index != poses_.size())
    throw ValueError("keyframe " + std::to_string(index) + " out of order (expected " +
                     std::to_string(poses_.size()) + ")");
  if (!T_odom_keyframe.R.allFinite() || !T_odom_keyframe.t.allFinite())
    throw ValueError("keyframe " + std::to_string(index) + ": non-finite pose");
  poses_.push_back(T_odom_keyframe);
  if (index == 0) return;
  if (!T_prev_this.t.allFinite() || !T_prev_this.R.allFinite() || !information.allFinite())
    throw ValueError("keyframe " + std::to_string(index) + ": non-finite odometry");
  RelativePoseFactor f;
  f.from = Key::Pose(robot_, index - 1);
  f.to = Key::Pose(robot_, index);
  f.T_from_to = T_prev_this;
  f.information = information;
  f.ComputeIsotropicWeights();
  odometry_.push_back(f);
}

void ModelMatcher::SetOwnModels(discovery::ModelList list) {
  if (list.robot != robot_)
    throw ValueError("models of robot " + std::to_string(list.robot) + " given as robot " +
                     std::to_string(robot_) + "'s own");
  own_ = std::move(list);
}

void ModelMatcher::AddOwnView(discovery::KeyframeView view) {
  if (view.robot != robot_)
    throw ValueError("a view of robot " + std::to_string(view.robot) + " given as own");
  own_views_[view.keyframe] = std::move(view);
}

void ModelMatcher::SetPeerModels(discovery::ModelList list) {
  if (list.robot == robot_) throw ValueError("the robot's own models given as a peer's");
  const uint32_t peer = list.robot;
  peer_models_[peer] = std::move(list);
}

void ModelMatcher::AddPeerView(discovery::KeyframeView view) {
  if (view.robot == robot_) throw ValueError("the robot's own view given as a peer's");
  const uint32_t peer = view.robot;
  peer_views_[peer][view.keyframe] = std::move(view);
}

std::vector<const discovery::KeyframeView*> ModelMatcher::ViewsToShare() const {
  std::vector<const discovery::KeyframeView*> out;
  for (const auto& [k, v] : own_views_) {
    if (out.size() >= static_cast<std::size_t>(params_.share_views)) break;
    out.push_back(&v);
  }
  return out;
}

const discovery::ModelList* ModelMatcher::own_models() const { return own_ ? &*own_ : nullptr; }

std::vector<uint32_t> ModelMatcher::Peers() const {
  std::vector<uint32_t> out;
  for (const auto& [p, l] : peer_models_) out.push_back(p);
  return out;
}

std::size_t ModelMatcher::PeerViews(uint32_t peer) const {
  const auto it = peer_views_.find(peer);
  return it == peer_views_.end() ? 0 : it->second.size();
}

namespace {

std::vector<discovery::KeyframeView> Values(const std::map<uint64_t, discovery::KeyframeView>& m) {
  std::vector<discovery::KeyframeView> out;
  for (const auto& [k, v] : m) out.push_back(v);
  return out;
}

}  // namespace

std::vector<ModelPairMatch> ModelMatcher::MatchPeer(uint32_t peer) const {
  std::vector<ModelPairMatch> out;
  const auto pm = peer_models_.find(peer);
  const auto pv = peer_views_.find(peer);
  if (!own_ || own_->objects.empty() || own_views_.empty() || pm == peer_models_.end() ||
      pm->second.objects.empty() || pv == peer_views_.end() || pv->second.empty())
    return out;
  const discovery::ModelList& theirs = pm->second;
  const std::vector<discovery::KeyframeView> own_views = Values(own_views_);
  const std::vector<discovery::KeyframeView> peer_views = Values(pv->second);
  const std::size_t na =
      std::min(own_->objects.size(), static_cast<std::size_t>(params_.max_objects));
  const std::size_t nb =
      std::min(theirs.objects.size(), static_cast<std::size_t>(params_.max_objects));
  // Each peer model's points and scene once, not once per own model.
  std::vector<Points> models_b(nb);
  std::vector<Scene> scenes_b(nb);
  for (std::size_t j = 0; j < nb; ++j) {
    models_b[j] = discovery::DescriptorPoints(theirs.objects[j]);
    scenes_b[j] = SceneFromViews(theirs.objects[j], theirs.floor_odom, peer_views, params_.scene);
  }
  for (std::size_t i = 0; i < na; ++i) {
    const discovery::ModelDescriptor& a = own_->objects[i];
    const Points model_a = discovery::DescriptorPoints(a);
    const Scene scene_a = SceneFromViews(a, own_->floor_odom, own_views, params_.scene);
    for (std::size_t j = 0; j < nb; ++j) {
      const discovery::ModelDescriptor& b = theirs.objects[j];
      const Points& model_b = models_b[j];
      const Scene& scene_b = scenes_b[j];
      ModelPairMatch m;
      m.peer = peer;
      m.own_model = a.id;
      m.peer_model = b.id;
      // Both up directions are the floor normals in the object frames (the model frames are
      // the odometry's axes).
      const Eigen::Vector3d up_a = a.T_odom_object.R.transpose() * a.up_odom;
      const Eigen::Vector3d up_b = b.T_odom_object.R.transpose() * b.up_odom;
      m.verified = MatchVerified(model_a, up_a, scene_a, model_b, up_b, scene_b, params_.match);
      if (m.matched()) {
        m.factor.from = Key::Object(robot_, static_cast<uint64_t>(a.id));
        m.factor.to = Key::Object(peer, static_cast<uint64_t>(b.id));
        m.factor.T_from_to = m.verified.match.T_a_b;
        m.factor.information = m.verified.match.information;
        m.factor.ComputeIsotropicWeights();
      }
      out.push_back(std::move(m));
    }
  }
  return out;
}

void ModelMatcher::UpdateObservations() const {
  if (!own_ || observations_for_ == own_->keyframe) return;
  observations_.clear();
  aligned_ = 0;
  for (const discovery::ModelDescriptor& d : own_->objects) {
    const Points model = discovery::DescriptorPoints(d);
    for (uint32_t k : d.keyframes) {
      const auto v = own_views_.find(k);
      if (v == own_views_.end() || v->second.model != d.id || k >= poses_.size()) continue;
      const Points segment = discovery::SegmentPoints(v->second);
      if (segment.empty()) continue;
      bool aligned = false;
      RelativePoseFactor f = ObservationFactor(
          model, d.T_odom_object, v->second.T_odom_camera, segment, Key::Pose(robot_, k),
          Key::Object(robot_, static_cast<uint64_t>(d.id)), params_.observation, &aligned);
      // The factor is from the keyframe's pose, the view from its camera: T_keyframe_object =
      // T_keyframe_camera T_camera_object. A constant left factor leaves the error
      // log(Z^-1 X_from^-1 X_to) of the camera's measurement, so its information, unchanged.
      const Pose3 T_keyframe_camera = poses_[k].Inverse() * v->second.T_odom_camera;
      f.T_from_to = T_keyframe_camera * f.T_from_to;
      f.ComputeIsotropicWeights();
      aligned_ += aligned;
      observations_.push_back(std::move(f));
    }
  }
  observations_for_ = own_->keyframe;
}

std::size_t ModelMatcher::num_observation_factors() const {
  UpdateObservations();
  return observations_.size();
}

std::size_t ModelMatcher::aligned_observations() const {
  UpdateObservations();
  return aligned_;
}

PoseGraph ModelMatcher::Graph(const std::vector<ModelPairMatch>& matches) const {
  UpdateObservations();
  PoseGraph g;
  for (std::size_t k = 0; k < poses_.size(); ++k) g.AddVariable(Key::Pose(robot_, k), poses_[k]);
  std::map<int, Pose3> own_objects;
  if (own_) {
    for (const auto& d : own_->objects) {
      g.AddVariable(Key::Object(robot_, static_cast<uint64_t>(d.id)), d.T_odom_object);
      own_objects[d.id] = d.T_odom_object;
    }
  }
  for (const auto& f : odometry_) g.AddFactor(f);
  for (const auto& f : observations_) {
    if (g.HasVariable(f.from) && g.HasVariable(f.to)) g.AddFactor(f);
  }
  for (const auto& m : matches) {
    if (!m.matched() || !own_objects.count(m.own_model)) continue;
    if (!g.HasVariable(m.factor.to))
      g.AddVariable(m.factor.to, own_objects.at(m.own_model) * m.factor.T_from_to);
    g.AddFactor(m.factor);
  }
  return g;
}

}  // namespace rendezvous::objects
