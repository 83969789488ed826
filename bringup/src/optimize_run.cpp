#include "optimize_run.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "rendezvous/eval/metrics.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/optimizer/centralized_solver.h"
#include "rendezvous/optimizer/certificate.h"
#include "rendezvous/optimizer/condensed_team.h"
#include "rendezvous/optimizer/dgs.h"

namespace rendezvous::cli {

namespace {
double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

namespace {

OptimizeResult RunDgs(const PoseGraph& graph, const OptimizeOptions& options) {
  optimizer::DgsParams params;
  params.order = options.jacobi ? optimizer::DgsOrder::kJacobi : optimizer::DgsOrder::kGaussSeidel;
  params.sor_gamma = options.sor_gamma;
  params.flagged_init = options.flagged_init;
  params.robot_order = options.order;
  params.refine = options.method == "dgs-refine";
  params.pose_passes = options.pose_passes;
  params.rotation_tolerance = options.tolerance;
  params.pose_tolerance = options.tolerance;
  OptimizeResult result;
  const optimizer::DgsSummary s =
      optimizer::RunDistributedGaussSeidel(graph, params, &result.poses);
  if (options.verbose) {
    for (const auto& [t, cost] : s.cost_trace) {
      std::fprintf(stderr, "[rendezvous] %.3f s: cost %.10g\n", t, cost);
    }
  }
  result.converged = s.converged;
  Json& r = result.report;
  r["method"] = options.method;
  r["objective"] = "chordal";
  r["robots"] = graph.RobotIds().size();
  r["poses"] = graph.NumVariables();
  r["edges"] = graph.NumFactors();
  r["inter_robot_edges"] = graph.NumInterRobotFactors();
  r["cost"] = s.final_cost;
  r["two_stage_cost"] = s.two_stage_cost;
  r["geodesic_cost"] = optimizer::GeodesicCost(graph, result.poses);
  Json iterations;
  iterations["rotation"] = s.rotation_iterations;
  iterations["pose"] = s.pose_iterations;
  iterations["refine"] = s.refine_steps;
  iterations["refine_inner"] = s.refine_inner_iterations;
  r["iterations"] = std::move(iterations);
  r["order"] = options.jacobi ? "jacobi" : "gauss-seidel";
  r["sor_gamma"] = options.sor_gamma;
  r["pose_passes"] = options.pose_passes;
  r["tolerance"] = options.tolerance;
  r["flagged_init"] = options.flagged_init;
  r["messages"] = s.messages;
  Json robots;
  for (const auto& rs : s.robots) {
    Json one;
    one["bytes"] = rs.bytes_sent;
    one["messages"] = rs.messages_sent;
    one["separators"] = rs.separators;
    one["poses"] = rs.poses;
    robots["robot" + std::to_string(rs.robot)] = std::move(one);
  }
  Json bytes;
  bytes["total"] = s.bytes_sent;
  bytes["robots"] = std::move(robots);
  r["bytes_sent"] = std::move(bytes);
  r["payload_min_bytes"] = s.payload_min_bytes;
  r["bytes_over_payload"] = s.payload_min_bytes ? double(s.bytes_sent) / s.payload_min_bytes : 0.0;
  r["wall_time_s"] = s.wall_time_s;
  r["converged"] = s.converged;
  r["termination"] = s.converged ? "convergence" : "no_convergence";
  r["message"] = s.message;
  return result;
}

}  // namespace

void AddMergedCost(const PoseGraph& graph, const std::vector<Pose3>& team, int max_iterations,
                   Json* report) {
  // The final merge (Lazaro et al. Sec. V-C): all robots' graphs together, started from the
  // team estimate. Their own factors and the inter-robot edges only: the condensed factors
  // summarise those same own factors and would count them twice.
  std::vector<Pose3> merged = team;
  optimizer::SolverParams p;
  p.max_iterations = max_iterations;
  const optimizer::Summary s = optimizer::SolveCentralized(graph, &merged, p);
  (*report)["merged_cost"] = optimizer::ChordalCost(graph, merged);
  (*report)["merged_iterations"] = s.iterations;
  (*report)["merged_converged"] = s.converged();
}

namespace {

OptimizeResult RunCondensed(const PoseGraph& graph, const OptimizeOptions& options) {
  optimizer::CondensedTeamParams params;
  params.sharing = options.method == "condensed-ideal" ? optimizer::TeamSharing::kIdeal
                                                       : optimizer::TeamSharing::kCondensed;
  params.steps = options.steps;
  params.max_iterations = options.max_iterations;
  OptimizeResult result;
  const optimizer::CondensedSummary s = optimizer::RunCondensedTeam(graph, params, &result.poses);
  result.converged = s.converged;
  Json& r = result.report;
  r["method"] = options.method;
  r["objective"] = "geodesic";  // each robot's solve; `cost` is the SE-Sync objective
  r["robots"] = graph.RobotIds().size();
  r["poses"] = graph.NumVariables();
  r["edges"] = graph.NumFactors();
  r["inter_robot_edges"] = graph.NumInterRobotFactors();
  r["cost"] = s.cost;
  r["geodesic_cost"] = s.geodesic_cost;
  AddMergedCost(graph, result.poses, options.max_iterations, &r);
  r["steps"] = options.steps;
  r["messages"] = s.messages;
  r["max_message_bytes"] = s.max_message_bytes;
  Json robots;
  for (const auto& rs : s.robots) {
    Json one;
    one["bytes"] = rs.bytes_sent;
    one["messages"] = rs.messages_sent;
    one["max_message_bytes"] = rs.max_message_bytes;
    one["poses"] = rs.poses;
    one["peers"] = rs.peers;
    robots["robot" + std::to_string(rs.robot)] = std::move(one);
  }
  Json links;
  for (const auto& [ab, bytes] : s.link_bytes) {
    links[std::to_string(ab.first) + "->" + std::to_string(ab.second)] = bytes;
  }
  Json bytes;
  bytes["total"] = s.bytes_sent;
  bytes["robots"] = std::move(robots);
  bytes["links"] = std::move(links);
  r["bytes_sent"] = std::move(bytes);
  Json timeline = Json::array();
  for (const auto& st : s.timeline) {
    timeline.push_back({{"step", st.step},
                        {"robot", st.robot},
                        {"own_poses", st.own_poses},
                        {"variables", st.variables},
                        {"factors", st.factors},
                        {"solve_time_s", st.solve_time_s},
                        {"condense_time_s", st.condense_time_s},
                        {"bytes_received", st.bytes_received}});
  }
  r["timeline"] = std::move(timeline);
  r["wall_time_s"] = s.wall_time_s;
  r["converged"] = s.converged;
  r["termination"] = s.converged ? "convergence" : "no_convergence";
  r["message"] = s.message;
  if (options.verbose) {
    std::fprintf(stderr, "[rendezvous] %s: %zu messages, %zu bytes, largest %zu bytes\n",
                 options.method.c_str(), s.messages, s.bytes_sent, s.max_message_bytes);
  }
  return result;
}

}  // namespace

bool UsesRobust(const PoseGraph& graph, const OptimizeOptions& options) {
  if (options.robust == "none") return false;
  const bool rejecting_method =
      options.method == "centralized" || options.method == "dgs" || options.method == "dgs-refine";
  if (!rejecting_method) {
    if (options.robust_explicit) {
      throw ConfigError("--robust",
                        "only methods centralized, dgs and dgs-refine reject "
                        "outliers (got --method " +
                            options.method + ")");
    }
    return false;
  }
  const bool inter = RobustEdgesInterOnly(options.robust_edges);
  bool judged = false, inter_robot = false;
  for (const auto& f : graph.factors()) {
    judged = judged || optimizer::IsJudgedLoopClosure(f, inter);
    inter_robot = inter_robot || f.IsInterRobot();
  }
  // The default is for teams: a single-robot graph is solved as it is unless asked.
  if (!options.robust_explicit && !inter_robot) return false;
  return judged;  // nothing to judge: the plain solve is the answer
}

bool RobustEdgesInterOnly(const std::string& edges) {
  if (edges == "inter") return true;
  if (edges == "all") return false;
  throw ConfigError("--robust-edges", "must be inter or all (got '" + edges + "')");
}

OptimizeResult RunOptimization(const PoseGraph& graph, const OptimizeOptions& options) {
  if (UsesRobust(graph, options)) return RunRobustOptimization(graph, options);
  if (options.method == "dgs" || options.method == "dgs-refine") return RunDgs(graph, options);
  if (options.method == "condensed" || options.method == "condensed-ideal") {
    return RunCondensed(graph, options);
  }
  if (options.method != "centralized") {
    throw ConfigError("--method", "unknown method '" + options.method +
                                      "' (expected centralized, dgs, dgs-refine, condensed or "
                                      "condensed-ideal)");
  }
  OptimizeResult result;
  const auto t0 = std::chrono::steady_clock::now();
  result.poses = optimizer::ChordalInitialization(graph);
  const double init_s = Since(t0);
  const double init_cost = optimizer::ChordalCost(graph, result.poses);
  if (options.verbose) {
    std::fprintf(stderr, "[rendezvous] chordal initialisation: cost %.10g (%.3f s)\n", init_cost,
                 init_s);
  }
  optimizer::SolverParams params;
  params.objective = options.objective;
  params.max_iterations = options.max_iterations;
  if (options.verbose) {
    params.progress = [](int it, double cost) {
      std::fprintf(stderr, "[rendezvous] iteration %d: cost %.10g\n", it, cost);
    };
  }
  const optimizer::Summary s = optimizer::SolveCentralized(graph, &result.poses, params);
  const double wall = Since(t0);
  result.converged = s.converged();

  Json& r = result.report;
  r["method"] = options.method;
  r["objective"] = optimizer::ToString(options.objective);
  r["robots"] = graph.RobotIds().size();
  r["poses"] = graph.NumVariables();
  r["edges"] = graph.NumFactors();
  r["inter_robot_edges"] = graph.NumInterRobotFactors();
  r["cost"] = optimizer::ChordalCost(graph, result.poses);
  r["geodesic_cost"] = optimizer::GeodesicCost(graph, result.poses);
  r["initial_cost"] = init_cost;
  r["objective_initial_cost"] = s.initial_cost;
  r["objective_final_cost"] = s.final_cost;
  r["iterations"] = s.iterations;
  r["wall_time_s"] = wall;
  r["init_time_s"] = init_s;
  r["solve_time_s"] = s.wall_time_s;
  r["solve_timings"] = {{"analyze_s", s.timings.analyze_s},
                        {"assemble_s", s.timings.assemble_s},
                        {"factorize_s", s.timings.factorize_s},
                        {"linear_solve_s", s.timings.linear_solve_s},
                        {"cost_s", s.timings.cost_s},
                        {"factorizations", s.factorizations},
                        {"lagged_steps", s.lagged_steps},
                        {"lagged_cg_iterations", s.lagged_cg_iterations},
                        {"gauss_newton_fallbacks", s.gauss_newton_fallbacks}};
  r["converged"] = s.converged();
  r["termination"] = optimizer::ToString(s.termination);
  r["message"] = s.message;
  if (options.certify) {
    AddCertificate(graph, result.poses, r["cost"].get<double>(), options.verbose, &r);
  }
  return result;
}

void AddCertificate(const PoseGraph& graph, const std::vector<Pose3>& poses, double cost,
                    bool verbose, Json* report) {
  const optimizer::Certificate c = optimizer::VerifyGlobalOptimality(graph, poses, cost);
  Json& r = *report;
  r["certified"] = c.certified;
  r["suboptimality_bound"] = c.suboptimality_bound;  // NaN (null) when Lanczos failed
  Json j;
  j["min_eigenvalue"] = c.min_eigenvalue;
  j["max_eigenvalue"] = c.max_eigenvalue;
  j["eta"] = c.eta;
  j["dimension"] = c.dimension;
  j["dual_bound"] = c.dual_bound;
  j["lanczos_iterations"] = c.lanczos_iterations;
  j["lanczos_converged"] = c.lanczos_converged;
  j["positive_definite_shift"] = c.positive_definite_shift;
  j["time_s"] = c.time_s;
  j["message"] = c.message;
  r["certificate"] = std::move(j);
  if (verbose) {
    std::fprintf(stderr,
                 "[rendezvous] certificate: %s, lambda_min %.3e (eta %.3e, d = %d), "
                 "suboptimality bound %.3e, %d Lanczos steps (%.3f s)\n",
                 c.certified ? "certified" : "not certified", c.min_eigenvalue, c.eta, c.dimension,
                 c.suboptimality_bound, c.lanczos_iterations, c.time_s);
  }
}

void AddGroundTruthErrors(const PoseGraph& graph, const std::vector<Pose3>& poses,
                          const std::vector<Pose3>& ground_truth, Json* report) {
  // One SE(3) Umeyama alignment for the whole team (its map shares one frame), then the
  // translation errors grouped per robot.
  Trajectory est, ref;
  for (size_t v = 0; v < poses.size(); ++v) {
    est.push_back({static_cast<double>(v), poses[v]});
    ref.push_back({static_cast<double>(v), ground_truth[v]});
  }
  const eval::AteResult ate_all = eval::ComputeAte(ref, est);
  std::map<uint32_t, std::pair<double, size_t>> per_robot;
  for (size_t k = 0; k < ate_all.pairs.size(); ++k) {
    auto& acc = per_robot[graph.KeyAt(ate_all.pairs[k].second).robot_id];
    acc.first += ate_all.errors[k] * ate_all.errors[k];
    acc.second += 1;
  }
  Json ate;
  for (const auto& [robot, acc] : per_robot) {
    ate["robot" + std::to_string(robot)] = std::sqrt(acc.first / acc.second);
  }
  (*report)["ate_m"] = std::move(ate);
  (*report)["ate_rmse_m"] = ate_all.translation.rmse;
}

void PrintSummary(const Json& report, std::ostream& out) {
  // The report is this program's own: a missing or mistyped field prints as 0 or "?".
  auto num = [&](const Json& j, const char* key) {
    return j.contains(key) && j[key].is_number() ? j[key].get<double>() : 0.0;
  };
  char line[256];
  std::snprintf(line, sizeof(line), "%-12s %8s %8s %8s %16s %8s %10s %9s\n", "method", "robots",
                "poses", "edges", "cost (SE-Sync)", "iters", "time [s]", "converged");
  out << line;
  double total_iters = 0;
  if (report.contains("iterations") && report["iterations"].is_object()) {
    for (const auto& [k, v] : report["iterations"].items()) {
      if (k != "refine_inner" && v.is_number()) total_iters += v.get<double>();
    }
  } else {
    total_iters = num(report, "iterations");
  }
  const std::string method = report.contains("method") && report["method"].is_string()
                                 ? report["method"].get<std::string>()
                                 : "?";
  const bool converged = report.contains("converged") && report["converged"].is_boolean() &&
                         report["converged"].get<bool>();
  std::snprintf(line, sizeof(line), "%-12s %8.0f %8.0f %8.0f %16.10g %8.0f %10.3f %9s\n",
                method.c_str(), num(report, "robots"), num(report, "poses"), num(report, "edges"),
                num(report, "cost"), total_iters, num(report, "wall_time_s"),
                converged ? "yes" : "no");
  out << line;
  if (report.contains("certified") && report.contains("certificate")) {
    const Json& c = report["certificate"];
    std::snprintf(
        line, sizeof(line),
        "certified: %s (lambda_min %.3e, eta %.3e), suboptimality bound %.3e (%.3f s)\n",
        report["certified"].is_boolean() && report["certified"].get<bool>() ? "yes" : "no",
        num(c, "min_eigenvalue"), num(c, "eta"), num(report, "suboptimality_bound"),
        num(c, "time_s"));
    out << line;
  }
  if (report.contains("centralized_cost")) {
    std::snprintf(line, sizeof(line), "centralized optimum of the same graph: %.10g\n",
                  num(report, "centralized_cost"));
    out << line;
  }
  if (report.contains("bytes_sent")) {
    if (report.contains("payload_min_bytes")) {
      std::snprintf(line, sizeof(line),
                    "exchanged %.0f bytes in %.0f messages (payload minimum %.0f)\n",
                    num(report["bytes_sent"], "total"), num(report, "messages"),
                    num(report, "payload_min_bytes"));
    } else {
      std::snprintf(line, sizeof(line), "exchanged %.0f bytes in %.0f messages\n",
                    num(report["bytes_sent"], "total"), num(report, "messages"));
    }
    out << line;
  }
  if (report.contains("merged_cost")) {
    std::snprintf(line, sizeof(line), "final merge of all graphs: cost %.10g (%.0f iterations)\n",
                  num(report, "merged_cost"), num(report, "merged_iterations"));
    out << line;
  }
  if (report.contains("max_message_bytes")) {
    std::snprintf(line, sizeof(line), "largest message: %.0f bytes\n",
                  num(report, "max_message_bytes"));
    out << line;
  }
  if (report.contains("ate_m")) {
    out << "ATE against ground truth (translation RMSE, m):\n";
    for (const auto& [robot, value] : report["ate_m"].items()) {
      std::snprintf(line, sizeof(line), "  %-10s %10.4f\n", robot.c_str(),
                    value.is_number() ? value.get<double>() : 0.0);
      out << line;
    }
  }
}

}  // namespace rendezvous::cli
