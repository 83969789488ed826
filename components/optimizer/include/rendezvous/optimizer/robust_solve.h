// Outlier rejection before a final solve: PCM, then GNC-TLS around the centralized or the
// distributed (DGS) solver; returns which loop closures are rejected and the graph without them.
#pragma once

#include <cstddef>
#include <vector>

#include "rendezvous/interfaces/pose_graph.h"
#include "rendezvous/optimizer/centralized_solver.h"
#include "rendezvous/optimizer/dgs.h"
#include "rendezvous/optimizer/robust.h"

namespace rendezvous::optimizer {

struct RobustParams {
  RobustMode mode = RobustMode::kNone;
  /// GNC judges inter-robot loop closures only (the default of `rendezvous optimize` and of
  /// experiments, `--robust-edges inter`); false: every loop closure, intra-robot ones too.
  /// PCM always judges inter-robot loop closures only.
  bool inter_robot_only = false;
  PcmParams pcm;
  GncParams gnc;
  /// GNC's inner solver: false = centralized Gauss-Newton (warm-started at the previous
  /// outer iteration's estimate), true = RunDistributedGaussSeidel with `dgs` (each outer
  /// iteration a full distributed solve; weights computed per robot from exchanged poses).
  bool distributed = false;
  SolverParams solver;
  DgsParams dgs;
};

struct RobustResult {
  std::vector<bool> rejected;  ///< per factor of the input graph
  PcmSummary pcm;              ///< empty unless the mode uses PCM
  GncSummary gnc;              ///< empty unless the mode uses GNC
  size_t gnc_inner_solves = 0;
  /// Distributed GNC: what the inner DGS solves exchanged, plus the weight protocol (separator
  /// poses for the residuals, the r_max max-consensus, a stop flag per robot and iteration).
  size_t gnc_solver_bytes = 0, gnc_solver_messages = 0;
  size_t gnc_weight_bytes = 0, gnc_weight_messages = 0;
  double wall_time_s = 0.0;
  PoseGraph kept;  ///< the input without the rejected factors
  /// Dropping the rejected factors would disconnect the graph: they stay in `kept` with the
  /// GNC weight floor instead.
  bool kept_with_floor = false;
};

/// Runs the mode's stages on `graph`. Throws ConfigError for bad params, and what the inner
/// solver throws.
RobustResult RejectOutliers(const PoseGraph& graph, const RobustParams& params);

}  // namespace rendezvous::optimizer
