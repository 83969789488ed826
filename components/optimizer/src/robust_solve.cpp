#include "rendezvous/optimizer/robust_solve.h"

#include <chrono>

namespace rendezvous::optimizer {

RobustResult RejectOutliers(const PoseGraph& graph, const RobustParams& params) {
  const auto t0 = std::chrono::steady_clock::now();
  RobustResult out;
  const size_t n = graph.NumFactors();
  out.rejected.assign(n, false);
  if (UsesPcm(params.mode)) {
    out.pcm = RunPcm(graph, params.pcm);
    out.rejected = out.pcm.rejected;
  }
  if (UsesGnc(params.mode)) {
    // GNC sees the graph PCM left; its factor k maps back to input factor index[k].
    std::vector<size_t> index;
    PoseGraph rest;
    for (size_t v = 0; v < graph.NumVariables(); ++v) rest.AddVariable(graph.KeyAt(v));
    for (size_t k = 0; k < n; ++k) {
      if (out.rejected[k]) continue;
      index.push_back(k);
      rest.AddFactor(graph.factors()[k]);
    }
    std::vector<bool> judged(rest.NumFactors());
    for (size_t k = 0; k < judged.size(); ++k)
      judged[k] = IsJudgedLoopClosure(rest.factors()[k], params.inter_robot_only);
    const uint32_t robots = static_cast<uint32_t>(rest.RobotIds().size());
    WeightedSolveFn solve;
    ResidualsFn residuals;
    if (params.distributed) {
      solve = [&](const PoseGraph& g, std::vector<Pose3>* poses) {
        const DgsSummary s = RunDistributedGaussSeidel(g, params.dgs, poses);
        out.gnc_solver_bytes += s.bytes_sent;
        out.gnc_solver_messages += s.messages;
        ++out.gnc_inner_solves;
      };
      residuals = [&](const std::vector<Pose3>& poses) {
        // Each robot also tells every other whether its weights are still changing
        // (1 byte + 16-byte header), so all stop at the same outer iteration.
        out.gnc_weight_messages += size_t{robots} * (robots - 1);
        out.gnc_weight_bytes += size_t{robots} * (robots - 1) * 17;
        return FactorChordalCostsByRobot(rest, poses, &out.gnc_weight_bytes,
                                         &out.gnc_weight_messages);
      };
      // The initial mu needs the team's largest residual: a max-consensus of one double.
      out.gnc_weight_messages += size_t{robots} * (robots - 1);
      out.gnc_weight_bytes += size_t{robots} * (robots - 1) * 24;
    } else {
      solve = [&](const PoseGraph& g, std::vector<Pose3>* poses) {
        if (poses->size() != g.NumVariables()) *poses = ChordalInitialization(g);
        SolveCentralized(g, poses, params.solver);
        ++out.gnc_inner_solves;
      };
      residuals = [&](const std::vector<Pose3>& poses) { return FactorChordalCosts(rest, poses); };
    }
    std::vector<Pose3> poses;
    const GncSummary g = RunGnc(rest, judged, params.gnc, solve, residuals, &poses);
    out.gnc.converged = g.converged;
    out.gnc.message = g.message;
    out.gnc.outer_iterations = g.outer_iterations;
    out.gnc.final_mu = g.final_mu;
    out.gnc.weights.assign(n, 0.0);
    out.gnc.rejected.assign(n, false);
    for (size_t k = 0; k < index.size(); ++k) {
      out.gnc.weights[index[k]] = g.weights[k];
      out.gnc.rejected[index[k]] = g.rejected[k];
      if (g.rejected[k]) out.rejected[index[k]] = true;
    }
  }
  out.kept =
      WithoutFactors(graph, out.rejected, params.gnc.solve_weight_floor, &out.kept_with_floor);
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace rendezvous::optimizer
