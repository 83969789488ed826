// Point-landmark map scores (see point_landmark_metrics.h).
#include "rendezvous/eval/point_landmark_metrics.h"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "rendezvous/interfaces/assignment.h"
#include "rendezvous/interfaces/union_find.h"

namespace rendezvous::eval {
namespace {

constexpr size_t kNone = std::numeric_limits<size_t>::max();

struct Sighting {
  uint32_t robot = 0;
  uint64_t truth = 0;     // the log's landmark id
  Eigen::Vector2d z;      // measured position in the robot frame
  size_t object = kNone;  // its factor's landmark: slot in `objects`
};

Json Fraction(size_t correct, size_t total) {
  return total == 0 ? Json() : Json(static_cast<double>(correct) / static_cast<double>(total));
}

}  // namespace

Json ScorePointLandmarks(const PoseGraph& g, const std::vector<Pose3>& est, const PyfgDataset& d,
                         const std::map<uint32_t, Sim3>& frame,
                         const std::vector<std::set<uint32_t>>& teams, double gate_m) {
  // Landmark variables of the scored robots.
  std::vector<size_t> objects;  // variable indices
  std::map<size_t, size_t> object_slot;
  for (size_t v = 0; v < g.NumVariables(); ++v) {
    if (g.KeyAt(v).kind != KeyKind::kObject || !frame.count(g.KeyAt(v).robot_id)) continue;
    object_slot[v] = objects.size();
    objects.push_back(v);
  }
  auto slot_of = [&](const Key& k) {
    if (!g.HasVariable(k)) return kNone;
    const auto it = object_slot.find(g.IndexOf(k));
    return it == object_slot.end() ? kNone : it->second;
  };
  // Copies of one landmark joined by inter-robot object-object factors.
  UnionFind joined(objects.size());
  std::vector<std::pair<size_t, size_t>> joins;
  for (const auto& f : g.factors()) {
    if (f.from.kind != KeyKind::kObject || f.to.kind != KeyKind::kObject ||
        f.from.robot_id == f.to.robot_id)
      continue;
    const size_t a = slot_of(f.from), b = slot_of(f.to);
    if (a == kNone || b == kNone) continue;
    joined.Union(a, b);
    joins.push_back({a, b});
  }
  // The log's sightings; each pose-landmark factor is the sighting of its robot and pose with
  // the nearest measured position (within the g2o file's rounding).
  std::vector<Sighting> sightings;
  std::map<std::pair<uint32_t, uint64_t>, std::vector<size_t>> at_pose;
  std::set<uint64_t> observed;
  for (uint32_t r = 0; r < d.robots.size(); ++r) {
    for (const auto& o : d.robots[r].observations) {
      at_pose[{r, o.pose}].push_back(sightings.size());
      sightings.push_back({r, o.landmark, o.t_robot_landmark});
      observed.insert(o.landmark);
    }
  }
  for (const auto& f : g.factors()) {
    if (f.from.kind != KeyKind::kPose || f.to.kind != KeyKind::kObject ||
        f.from.robot_id != f.to.robot_id)
      continue;
    const size_t slot = slot_of(f.to);
    const auto candidates = at_pose.find({f.from.robot_id, f.from.index});
    if (slot == kNone || candidates == at_pose.end()) continue;
    size_t best = kNone;
    double best_d = 1e-3;
    for (size_t s : candidates->second) {
      const double dist = (sightings[s].z - f.T_from_to.t.head<2>()).norm();
      if (sightings[s].object == kNone && dist <= best_d) best = s, best_d = dist;
    }
    if (best != kNone) sightings[best].object = slot;
  }
  // Per team: its merged landmarks (the mean of each joined set's copies in the world frame)
  // matched one-to-one to the true landmarks.
  const std::vector<std::pair<uint64_t, Eigen::Vector2d>> truth(d.landmarks.begin(),
                                                                d.landmarks.end());
  std::vector<uint64_t> true_id_of(objects.size(), std::numeric_limits<uint64_t>::max());
  // The same landmarks matched by their sightings instead: the one-to-one matching of most
  // sightings agreeing (cost: their number short of the most any pair has), whatever the map's
  // accuracy (landmarks 0.2 m apart swap under a larger position error).
  std::vector<uint64_t> voted_id_of(objects.size(), std::numeric_limits<uint64_t>::max());
  std::vector<std::map<uint64_t, size_t>> votes(objects.size());
  for (const auto& s : sightings) {
    if (s.object != kNone) ++votes[s.object][s.truth];
  }
  size_t count = 0, matched = 0;
  double sum_sq = 0.0;
  Json per_robot_count = Json::object();
  for (const auto& team : teams) {
    std::map<size_t, std::pair<Eigen::Vector2d, int>> sets;  // root -> (sum, copies)
    for (size_t i = 0; i < objects.size(); ++i) {
      const Key& k = g.KeyAt(objects[i]);
      if (!team.count(k.robot_id)) continue;
      const Eigen::Vector2d p = (frame.at(k.robot_id) * est[objects[i]].t).head<2>();
      auto& s = sets.try_emplace(joined.Find(i), Eigen::Vector2d::Zero(), 0).first->second;
      s.first += p;
      ++s.second;
      const std::string rk = "robot" + std::to_string(k.robot_id);
      per_robot_count[rk] = per_robot_count.value(rk, 0) + 1;
    }
    std::vector<size_t> roots;
    Eigen::MatrixXd cost(static_cast<Eigen::Index>(sets.size()),
                         static_cast<Eigen::Index>(truth.size()));
    for (const auto& [root, s] : sets) {
      const Eigen::Vector2d p = s.first / s.second;
      for (size_t j = 0; j < truth.size(); ++j)
        cost(static_cast<Eigen::Index>(roots.size()), static_cast<Eigen::Index>(j)) =
            (p - truth[j].second).norm();
      roots.push_back(root);
    }
    count += sets.size();
    AssignmentParams ap;
    ap.max_cost = gate_m;
    const Assignment a = SolveAssignment(cost, ap);
    std::map<size_t, uint64_t> id_of_root;
    for (const auto& [i, j] : a.pairs) {
      id_of_root[roots[static_cast<size_t>(i)]] = truth[static_cast<size_t>(j)].first;
      sum_sq += cost(i, j) * cost(i, j);
      ++matched;
    }
    std::map<size_t, std::map<uint64_t, size_t>> root_votes;
    for (size_t i = 0; i < objects.size(); ++i) {
      if (!team.count(g.KeyAt(objects[i]).robot_id)) continue;
      for (const auto& [t, n] : votes[i]) root_votes[joined.Find(i)][t] += n;
    }
    Eigen::MatrixXd vote_cost = Eigen::MatrixXd::Zero(cost.rows(), cost.cols());
    for (size_t r = 0; r < roots.size(); ++r) {
      for (size_t j = 0; j < truth.size(); ++j) {
        const auto& v = root_votes[roots[r]];
        const auto it = v.find(truth[j].first);
        vote_cost(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(j)) =
            -static_cast<double>(it == v.end() ? 0 : it->second);
      }
    }
    if (vote_cost.size() > 0) vote_cost.array() -= vote_cost.minCoeff();
    std::map<size_t, uint64_t> voted_of_root;
    for (const auto& [i, j] : SolveAssignment(vote_cost).pairs)
      voted_of_root[roots[static_cast<size_t>(i)]] = truth[static_cast<size_t>(j)].first;
    for (size_t i = 0; i < objects.size(); ++i) {
      if (!team.count(g.KeyAt(objects[i]).robot_id)) continue;
      const auto it = id_of_root.find(joined.Find(i));
      if (it != id_of_root.end()) true_id_of[i] = it->second;
      const auto vt = voted_of_root.find(joined.Find(i));
      if (vt != voted_of_root.end()) voted_id_of[i] = vt->second;
    }
  }
  // Within robots: a sighting is right when its landmark is matched to its true id.
  size_t correct = 0, correct_by_votes = 0, unassociated = 0;
  std::map<uint32_t, std::pair<size_t, size_t>> by_robot;  // (correct, sightings)
  for (const auto& s : sightings) {
    auto& r = by_robot[s.robot];
    ++r.second;
    if (s.object == kNone) {
      ++unassociated;
      continue;
    }
    if (true_id_of[s.object] == s.truth) ++correct, ++r.first;
    if (voted_id_of[s.object] == s.truth) ++correct_by_votes;
  }
  Json per_robot = Json::object();
  for (const auto& [r, c] : by_robot)
    per_robot["robot" + std::to_string(r)] = Fraction(c.first, c.second);
  // Across robots: a join is right when both copies' sightings mostly belong to one true id.
  auto majority = [&](size_t i) {
    uint64_t id = std::numeric_limits<uint64_t>::max();
    size_t n = 0;
    for (const auto& [t, k] : votes[i]) {
      if (k > n) id = t, n = k;
    }
    return id;
  };
  size_t joins_correct = 0;
  for (const auto& [a, b] : joins) {
    const uint64_t ta = majority(a);
    joins_correct += ta != std::numeric_limits<uint64_t>::max() && ta == majority(b);
  }
  Json j;
  j["count"] = count;
  j["count_per_robot"] = std::move(per_robot_count);
  j["true_count"] = observed.size();
  j["matched"] = matched;
  j["gate_m"] = gate_m;
  j["position_rmse_m"] =
      matched == 0 ? Json() : Json(std::sqrt(sum_sq / static_cast<double>(matched)));
  Json acc;
  acc["within_robots"] = Fraction(correct, sightings.size());
  acc["within_robots_by_sightings"] = Fraction(correct_by_votes, sightings.size());
  acc["sightings"] = sightings.size();
  acc["correct"] = correct;
  acc["unassociated"] = unassociated;
  acc["per_robot"] = std::move(per_robot);
  acc["across_robots"] = Fraction(joins_correct, joins.size());
  acc["joins"] = joins.size();
  acc["joins_correct"] = joins_correct;
  j["association_accuracy"] = std::move(acc);
  return j;
}

}  // namespace rendezvous::eval
