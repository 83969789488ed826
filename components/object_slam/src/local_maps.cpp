#include "rendezvous/object_slam/local_maps.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/so3.h"
#include "rendezvous/optimizer/local_map_alignment.h"

namespace rendezvous::object_slam {
namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;

// A measurement perturbed in its factor's error coordinates (g2o geodesic error,
// e = (R_z^T (t' - t_z), Log(R_z^T R'))): t + R dt, R Exp(dtheta).
Pose3 Perturb(const Pose3& T, const Vector6& d) {
  return Pose3(T.R * so3::Exp(d.tail<3>()), T.t + T.R * d.head<3>());
}

// The geodesic error of `T` against `z` in those coordinates.
Vector6 ErrorAgainst(const Pose3& z, const Pose3& T) {
  Vector6 e;
  e.head<3>() = z.R.transpose() * (T.t - z.t);
  e.tail<3>() = so3::Log(z.R.transpose() * T.R);
  return e;
}

// Covariance of a measurement from its information: a tiny ridge keeps a rank-deficient
// information (a direction model alignment does not observe) invertible and huge there.
Matrix6 CovarianceOf(const Matrix6& information) {
  const Matrix6 ridge = information + 1e-9 * Matrix6::Identity();
  Matrix6 cov = ridge.ldlt().solve(Matrix6::Identity());
  return 0.5 * (cov + cov.transpose());
}

Pose3 CandidatePose(const Pose3& T_a_o, const Matrix3& S, const Pose3& T_b_o) {
  return T_a_o * Pose3(S, Eigen::Vector3d::Zero()).Inverse() * T_b_o.Inverse();
}

}  // namespace

bool LocalMapExchangeParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (nodes < 2) return fail("nodes must be >= 2");
  if (!(candidate_sigma_t_m > 0) || !std::isfinite(candidate_sigma_t_m))
    return fail("candidate_sigma_t_m must be finite and > 0");
  if (!(candidate_sigma_r_rad > 0) || !std::isfinite(candidate_sigma_r_rad))
    return fail("candidate_sigma_r_rad must be finite and > 0");
  if (!(max_tilt_rad > 0)) return fail("max_tilt_rad must be > 0");
  if (min_objects < 1) return fail("min_objects must be >= 1");
  return alignment.IsValid(why);
}

LocalMapExchangeParams LocalMapExchangeParams::FromParams(const ParamNode& n) {
  n.RequireOnlyKeys({"nodes", "candidate_sigma_t_m", "candidate_sigma_r_rad", "max_tilt_rad",
                     "min_objects", "alignment"});
  LocalMapExchangeParams p;
  p.nodes = static_cast<int>(n.GetInt("nodes", p.nodes));
  p.candidate_sigma_t_m = n.GetDouble("candidate_sigma_t_m", p.candidate_sigma_t_m);
  p.candidate_sigma_r_rad = n.GetDouble("candidate_sigma_r_rad", p.candidate_sigma_r_rad);
  p.max_tilt_rad = n.GetDouble("max_tilt_rad", p.max_tilt_rad);
  p.alignment = optimizer::LocalMapAlignmentParams::FromParams(n.Section("alignment"));
  if (!n.Section("alignment").Has("max_hypotheses"))
    p.alignment.max_hypotheses = DefaultAlignment().max_hypotheses;
  p.min_objects = static_cast<int>(n.GetInt("min_objects", p.min_objects));
  std::string why;
  if (!p.IsValid(&why)) throw ConfigError(n.Where(), why);
  return p;
}

SensedLocalMap LastNodes(const LandmarkMapper& mapper, int nodes) {
  SensedLocalMap out;
  out.robot = mapper.robot();
  const size_t n = mapper.num_keyframes();
  if (n == 0 || nodes < 1) return out;
  const size_t first = n > static_cast<size_t>(nodes) ? n - static_cast<size_t>(nodes) : 0;
  std::vector<Key> keys;
  for (size_t k = first; k < n; ++k) keys.push_back(Key::Pose(mapper.robot(), k));
  const PoseGraph graph = mapper.Graph();
  if (keys.size() == 1) {
    out.map.nodes.push_back({first, graph.Estimate(graph.IndexOf(keys[0])), Matrix6::Zero()});
  } else {
    // Lazaro et al. Sec. IV-B: the local map is the last nodes with their estimates; we add
    // their marginals relative to the newest node, which AlignLocalMaps's test uses.
    out.map = optimizer::LocalMapFromGraph(graph, graph.estimates(), keys, keys.back());
  }
  for (size_t k = first; k < n; ++k) {
    for (const auto& o : mapper.ObservationsAt(k)) {
      const ObjectObservation& m = o.observation;
      out.objects.push_back({k, o.landmark, m.class_id, m.T_robot_object, m.information});
    }
  }
  return out;
}

bool CandidateSource::operator<(const CandidateSource& o) const {
  return std::tie(a_node, a_ordinal, b_node, b_ordinal, symmetry_element) <
         std::tie(o.a_node, o.a_ordinal, o.b_node, o.b_ordinal, o.symmetry_element);
}

std::vector<std::pair<CandidateSource, optimizer::CandidateEdge>> MeasurementCandidates(
    const SensedLocalMap& a, const SensedLocalMap& b,
    const std::vector<YawSymmetry>& symmetry_of_class, const LocalMapExchangeParams& params) {
  // Ordinal of each measurement at its node, in the map's order.
  auto ordinals = [](const SensedLocalMap& m) {
    std::vector<uint64_t> out;
    std::map<uint64_t, uint64_t> count;
    for (const SensedObject& o : m.objects) out.push_back(count[o.node]++);
    return out;
  };
  const std::vector<uint64_t> ord_a = ordinals(a), ord_b = ordinals(b);
  Matrix6 floor = Matrix6::Zero();
  for (int i = 0; i < 6; ++i) {
    const double s = i < 3 ? params.candidate_sigma_t_m : params.candidate_sigma_r_rad;
    floor(i, i) = s * s;
  }
  std::vector<std::pair<CandidateSource, optimizer::CandidateEdge>> out;
  for (size_t i = 0; i < a.objects.size(); ++i) {
    const SensedObject& oa = a.objects[i];
    if (oa.class_id >= symmetry_of_class.size())
      throw ValueError("local map of robot " + std::to_string(a.robot) + ": objects[" +
                       std::to_string(i) + "]: class " + std::to_string(oa.class_id) +
                       " has no symmetry entry");
    const YawSymmetry& sym = symmetry_of_class[oa.class_id];
    if (sym.continuous()) continue;  // the yaw between the two maps is not observed
    const Matrix6 cov_a = CovarianceOf(oa.information) + floor;
    for (size_t j = 0; j < b.objects.size(); ++j) {
      const SensedObject& ob = b.objects[j];
      if (ob.class_id != oa.class_id) continue;
      const Matrix6 cov_b = CovarianceOf(ob.information) + floor;
      for (int k = 0; k < sym.order; ++k) {
        const Matrix3 S = Rz(2.0 * M_PI * k / sym.order);
        const Pose3 z = CandidatePose(oa.T_node_object, S, ob.T_node_object);
        if (std::acos(std::clamp(z.R(2, 2), -1.0, 1.0)) > params.max_tilt_rad) continue;
        // J_a, J_b: central differences of the edge's geodesic error in each measurement's
        // error coordinates; Sigma_z = J_a Sigma_a J_a^T + J_b Sigma_b J_b^T (first order), the
        // floors inside Sigma_a and Sigma_b: an object's rotation error moves the edge by its
        // lever arm to both nodes.
        Matrix6 J_a, J_b;
        constexpr double h = 1e-6;
        for (int c = 0; c < 6; ++c) {
          Vector6 d = Vector6::Zero();
          d(c) = h;
          J_a.col(c) =
              (ErrorAgainst(z, CandidatePose(Perturb(oa.T_node_object, d), S, ob.T_node_object)) -
               ErrorAgainst(z, CandidatePose(Perturb(oa.T_node_object, -d), S, ob.T_node_object))) /
              (2 * h);
          J_b.col(c) =
              (ErrorAgainst(z, CandidatePose(oa.T_node_object, S, Perturb(ob.T_node_object, d))) -
               ErrorAgainst(z, CandidatePose(oa.T_node_object, S, Perturb(ob.T_node_object, -d)))) /
              (2 * h);
        }
        Matrix6 cov = J_a * cov_a * J_a.transpose() + J_b * cov_b * J_b.transpose();
        cov = 0.5 * (cov + cov.transpose());
        optimizer::CandidateEdge e;
        e.a = oa.node;
        e.b = ob.node;
        e.T_a_b = z;
        e.information = cov.ldlt().solve(Matrix6::Identity());
        e.information = 0.5 * (e.information + e.information.transpose());
        out.push_back({{oa.node, ord_a[i], ob.node, ord_b[j], k, oa.landmark, ob.landmark}, e});
      }
    }
  }
  return out;
}

LocalMapMatcher::LocalMapMatcher(uint32_t robot, uint32_t peer,
                                 std::vector<YawSymmetry> symmetry_of_class,
                                 const LocalMapExchangeParams& params)
    : robot_(robot),
      peer_(peer),
      symmetry_(std::move(symmetry_of_class)),
      params_(params),
      pool_(params.alignment) {
  std::string why;
  if (!params_.IsValid(&why)) throw ConfigError("local_maps", why);
}

LocalMapMatcher::Update LocalMapMatcher::Align(const SensedLocalMap& mine,
                                               const SensedLocalMap& theirs) {
  Update u;
  for (const auto& [source, edge] : MeasurementCandidates(mine, theirs, symmetry_, params_)) {
    if (pooled_.count(source)) continue;  // measurements never change once made
    const uint64_t id = pool_.Add(edge);
    pooled_[source] = id;
    source_of_[id] = source;
    ++u.added;
  }
  // Distinct objects of each map among the inliers, by their measurements' landmarks.
  auto distinct = [&](const std::vector<uint64_t>& inliers) {
    std::set<uint64_t> la, lb;
    for (uint64_t id : inliers) {
      const CandidateSource& s = source_of_.at(id);
      la.insert(s.a_landmark);
      lb.insert(s.b_landmark);
    }
    return std::min(la.size(), lb.size());
  };
  u.pool = pool_.Align(mine.map, theirs.map,
                       [&](const std::vector<uint64_t>& inliers, std::string* why) {
                         u.objects = distinct(inliers);
                         if (u.objects >= static_cast<size_t>(params_.min_objects)) return true;
                         *why = std::to_string(inliers.size()) + " consistent candidates on " +
                                std::to_string(u.objects) + " distinct objects, " +
                                std::to_string(params_.min_objects) + " needed";
                         return false;
                       });
  const auto termination = u.pool.alignment.termination;
  if (termination == optimizer::LocalMapAlignmentTermination::kAligned) {
    u.accepted = true;
    ++accepted_alignments_;
    accepted_.insert(u.pool.inliers.begin(), u.pool.inliers.end());
  } else if (termination != optimizer::LocalMapAlignmentTermination::kNoCandidates) {
    ++rejected_alignments_;
  }
  for (uint64_t id : u.pool.dropped) accepted_.erase(id);
  const std::vector<RelativePoseFactor> before = edges_;
  RebuildEdges();
  u.edges_changed = edges_.size() != before.size();
  for (size_t i = 0; !u.edges_changed && i < edges_.size(); ++i)
    u.edges_changed = edges_[i].from != before[i].from || edges_[i].to != before[i].to;
  return u;
}

void LocalMapMatcher::RebuildEdges() {
  edges_.clear();
  std::set<std::pair<uint64_t, uint64_t>> used_a, used_b;
  for (const optimizer::PooledCandidate& c : pool_.kept()) {
    if (!accepted_.count(c.id)) continue;
    const CandidateSource& s = source_of_.at(c.id);
    if (used_a.count({s.a_node, s.a_ordinal}) || used_b.count({s.b_node, s.b_ordinal})) continue;
    used_a.insert({s.a_node, s.a_ordinal});
    used_b.insert({s.b_node, s.b_ordinal});
    RelativePoseFactor f;
    f.from = Key::Pose(robot_, c.edge.a);
    f.to = Key::Pose(peer_, c.edge.b);
    f.T_from_to = c.edge.T_a_b;
    f.information = c.edge.information;
    f.ComputeIsotropicWeights();
    edges_.push_back(f);
  }
}

}  // namespace rendezvous::object_slam
