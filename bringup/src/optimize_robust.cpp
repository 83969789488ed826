// `rendezvous optimize --robust`: outlier rejection before the method's solve, and the report
// fields that list what was rejected.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>

#include "optimize_run.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/optimizer/objective.h"
#include "rendezvous/optimizer/robust_solve.h"

namespace rendezvous::cli {

namespace {

Json RobustEdgeId(const Key& key, bool symbols) {
  return symbols ? Json(GtsamSymbolFromKey(key)) : Json(key.index);
}

}  // namespace

void AddRobustReport(const PoseGraph& graph, const optimizer::RobustResult& rr,
                     optimizer::RobustMode mode, bool symbols, bool distributed, Json* report) {
  Json& r = *report;
  r["robust"] = optimizer::ToString(mode);
  Json rejected = Json::array();
  std::map<std::pair<uint32_t, uint32_t>, std::pair<size_t, size_t>> per_pair;  // (lcs, rejected)
  size_t loop_closures = 0;
  for (size_t k = 0; k < graph.NumFactors(); ++k) {
    const auto& f = graph.factors()[k];
    if (optimizer::IsOdometry(f)) continue;
    ++loop_closures;
    auto& cell = per_pair[std::minmax(f.from.robot_id, f.to.robot_id)];
    ++cell.first;
    if (!rr.rejected[k]) continue;
    ++cell.second;
    rejected.push_back(Json::array({RobustEdgeId(f.from, symbols), RobustEdgeId(f.to, symbols)}));
  }
  r["loop_closures"] = loop_closures;
  r["rejected_count"] = rejected.size();
  r["rejected_edges"] = std::move(rejected);
  Json pairs = Json::array();
  for (const auto& [ab, cell] : per_pair) {
    pairs.push_back(
        {{"robots", {ab.first, ab.second}}, {"loop_closures", cell.first}, {"count", cell.second}});
  }
  r["rejected_edges_per_robot_pair"] = std::move(pairs);
  r["rejected_kept_with_floor"] = rr.kept_with_floor;
  if (optimizer::UsesPcm(mode)) {
    Json pcm;
    Json pp = Json::array();
    for (const auto& s : rr.pcm.pairs) {
      pp.push_back({{"robots", {s.robot_a, s.robot_b}},
                    {"candidates", s.candidates},
                    {"consistent_pairs", s.consistent},
                    {"kept", s.kept},
                    {"untested_pairs", s.unjudged},
                    {"exact", s.exact}});
    }
    pcm["pairs"] = std::move(pp);
    pcm["bytes"] = rr.pcm.bytes_sent;
    pcm["messages"] = rr.pcm.messages_sent;
    r["pcm"] = std::move(pcm);
  }
  if (optimizer::UsesGnc(mode)) {
    Json gnc;
    gnc["outer_iterations"] = rr.gnc.outer_iterations;
    gnc["inner_solves"] = rr.gnc_inner_solves;
    gnc["final_mu"] = rr.gnc.final_mu;
    gnc["converged"] = rr.gnc.converged;
    gnc["message"] = rr.gnc.message;
    if (distributed) {
      gnc["solver_bytes"] = rr.gnc_solver_bytes;
      gnc["solver_messages"] = rr.gnc_solver_messages;
      gnc["weight_bytes"] = rr.gnc_weight_bytes;
      gnc["weight_messages"] = rr.gnc_weight_messages;
    }
    r["gnc"] = std::move(gnc);
  }
}

OptimizeResult RunRobustOptimization(const PoseGraph& graph, const OptimizeOptions& options) {
  const optimizer::RobustMode mode = optimizer::RobustModeFromString(options.robust, "--robust");
  const bool dgs = options.method == "dgs" || options.method == "dgs-refine";
  if (!dgs && options.method != "centralized") {
    throw ConfigError("--robust",
                      "only methods centralized, dgs and dgs-refine reject outliers (got "
                      "--method " +
                          options.method + ")");
  }
  optimizer::RobustParams params;
  params.mode = mode;
  params.inter_robot_only = RobustEdgesInterOnly(options.robust_edges);
  params.distributed = dgs;
  params.solver.max_iterations = options.max_iterations;
  params.dgs.order =
      options.jacobi ? optimizer::DgsOrder::kJacobi : optimizer::DgsOrder::kGaussSeidel;
  params.dgs.sor_gamma = options.sor_gamma;
  params.dgs.flagged_init = options.flagged_init;
  params.dgs.robot_order = options.order;
  params.dgs.refine = options.method == "dgs-refine";
  params.dgs.pose_passes = options.pose_passes;
  params.dgs.rotation_tolerance = options.tolerance;
  params.dgs.pose_tolerance = options.tolerance;
  const optimizer::RobustResult rr = optimizer::RejectOutliers(graph, params);

  OptimizeOptions plain = options;
  plain.robust = "none";
  OptimizeResult result = RunOptimization(rr.kept, plain);
  Json& r = result.report;
  r["cost_all_edges"] = optimizer::ChordalCost(graph, result.poses);
  r["robust_time_s"] = rr.wall_time_s;
  if (r.contains("wall_time_s") && r["wall_time_s"].is_number()) {
    r["wall_time_s"] = r["wall_time_s"].get<double>() + rr.wall_time_s;
  }
  AddRobustReport(graph, rr, mode, options.g2o_symbol_keys, dgs, &r);
  r["robust_edges"] = options.robust_edges;
  if (options.verbose) {
    std::fprintf(stderr, "[rendezvous] robust %s: rejected %zu of %zu loop closures (%.3f s)\n",
                 options.robust.c_str(), r["rejected_count"].get<size_t>(),
                 r["loop_closures"].get<size_t>(), rr.wall_time_s);
  }
  return result;
}

}  // namespace rendezvous::cli
