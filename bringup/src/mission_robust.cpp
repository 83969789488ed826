// Outlier rejection for object missions (see mission_robust.h).
#include "mission_robust.h"

#include <chrono>
#include <map>
#include <set>

#include "optimize_run.h"
#include "rendezvous/interfaces/so3.h"
#include "rendezvous/optimizer/robust_solve.h"

namespace rendezvous::cli {

bool WrongPoseEdge(const RelativePoseFactor& f, const simulator::ObjectWorld& world,
                   double* chi2_out) {
  if (!f.IsInterRobot() || f.from.kind != KeyKind::kPose || f.to.kind != KeyKind::kPose)
    return false;
  if (f.from.robot_id >= world.robots.size() || f.to.robot_id >= world.robots.size()) return false;
  const auto& a = world.robots[f.from.robot_id].T_world_robot;
  const auto& b = world.robots[f.to.robot_id].T_world_robot;
  if (f.from.index >= a.size() || f.to.index >= b.size()) return false;
  const Pose3 truth = a[f.from.index].Inverse() * b[f.to.index];
  Vector6 e;
  e.head<3>() = f.T_from_to.R.transpose() * (truth.t - f.T_from_to.t);
  e.tail<3>() = so3::Log(f.T_from_to.R.transpose() * truth.R);
  const double chi2 = e.dot(f.information * e);
  if (chi2_out) *chi2_out = chi2;
  return chi2 > 16.81;
}

Json RejectMissionOutliers(const ExperimentConfig& cfg, const simulator::ObjectWorld& world,
                           const std::vector<int>& team, PoseGraph* graph) {
  const auto t0 = std::chrono::steady_clock::now();
  optimizer::RobustParams rp;
  rp.mode = optimizer::RobustModeFromString(cfg.robust, cfg.robust_where);
  rp.inter_robot_only = true;
  rp.distributed = true;
  rp.dgs = cfg.dgs;
  // Per team (robots joined by inter-robot factors): the distributed solver needs one.
  std::vector<bool> rejected(graph->NumFactors(), false);
  optimizer::RobustResult last;
  std::map<int, std::set<uint32_t>> members;
  for (uint32_t r = 0; r < team.size(); ++r) members[team[r]].insert(r);
  for (const auto& [label, robots] : members) {
    if (robots.size() < 2) continue;
    PoseGraph sub;
    std::vector<size_t> index;  // sub factor -> graph factor
    for (size_t v = 0; v < graph->NumVariables(); ++v) {
      if (robots.count(graph->KeyAt(v).robot_id))
        sub.AddVariable(graph->KeyAt(v), graph->Estimate(v));
    }
    for (size_t k = 0; k < graph->NumFactors(); ++k) {
      const auto& f = graph->factors()[k];
      if (robots.count(f.from.robot_id) && robots.count(f.to.robot_id)) {
        sub.AddFactor(f);
        index.push_back(k);
      }
    }
    optimizer::RobustResult rr = optimizer::RejectOutliers(sub, rp);
    for (size_t k = 0; k < index.size(); ++k) rejected[index[k]] = rr.rejected[k];
    // One team's PCM and GNC statistics per run are kept (the last team's): missions have one
    // team when the robots meet at all.
    rr.rejected.clear();
    last = std::move(rr);
  }
  last.rejected = rejected;
  Json report;
  AddRobustReport(*graph, last, rp.mode, /*symbols=*/true, /*distributed=*/true, &report);
  report["robust_edges"] = "inter";
  // Truth: the inter-robot pose-pose edges right and wrong, kept and rejected.
  size_t right = 0, wrong = 0, rejected_right = 0, rejected_wrong = 0;
  PoseGraph kept;
  for (size_t v = 0; v < graph->NumVariables(); ++v)
    kept.AddVariable(graph->KeyAt(v), graph->Estimate(v));
  for (size_t k = 0; k < graph->NumFactors(); ++k) {
    const auto& f = graph->factors()[k];
    if (f.IsInterRobot() && f.from.kind == KeyKind::kPose && f.to.kind == KeyKind::kPose) {
      const bool bad = WrongPoseEdge(f, world);
      (bad ? wrong : right) += 1;
      if (rejected[k]) (bad ? rejected_wrong : rejected_right) += 1;
    }
    if (!rejected[k]) kept.AddFactor(f);
  }
  Json truth;
  truth["right"] = right;
  truth["wrong"] = wrong;
  truth["rejected_right"] = rejected_right;
  truth["rejected_wrong"] = rejected_wrong;
  const size_t kept_pose = right + wrong - rejected_right - rejected_wrong;
  truth["precision"] = kept_pose ? Json(double(right - rejected_right) / kept_pose) : Json(nullptr);
  truth["recall"] = right ? Json(double(right - rejected_right) / right) : Json(nullptr);
  report["robust_truth"] = std::move(truth);
  report["robust_time_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  *graph = std::move(kept);
  return report;
}

}  // namespace rendezvous::cli
