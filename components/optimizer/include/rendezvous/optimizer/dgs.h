// Two-stage Distributed Gauss-Seidel (Choudhary et al. ICRA 2016, IJRR 2017) with in-process
// agents that exchange only plain separator messages, plus refinement to the exact optimum.
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "rendezvous/interfaces/params.h"
#include "rendezvous/interfaces/pose_graph.h"

namespace rendezvous::optimizer {

enum class DgsStage : uint8_t { kRotation = 0, kPose = 1, kRefine = 2 };
std::string ToString(DgsStage stage);

/// What one robot sends one neighbour in one iteration: the current values of the sender's
/// separator poses that the neighbour's factors reference (9 rotation entries per pose in the
/// rotation stage, 6 tangent entries per pose in the pose and refinement stages).
struct SeparatorMessage {
  uint32_t from_robot = 0;
  uint32_t to_robot = 0;
  DgsStage stage = DgsStage::kRotation;
  uint32_t iteration = 0;
  bool initialized = false;       ///< flagged initialisation: the sender has an estimate
  bool converged = false;         ///< the sender's last change was below the stage threshold
  std::vector<uint32_t> indices;  ///< indices of the sender's separators (SeparatorIndexOfKey)
  std::vector<double> values;     ///< indices.size() * values_per_pose entries
  /// Bytes of the CDR-style encoding: header (from, to, stage, iteration, flags, count),
  /// 4 bytes per index and 8 per value.
  size_t EncodedSize() const;
  /// Bytes of the values alone (the payload minimum).
  size_t PayloadSize() const { return values.size() * sizeof(double); }
};

/// A separator's variable in a message: its index, with bit 31 set for an object landmark
/// (pose and object indices of one robot are separate sequences). Throws ValueError for an
/// index >= 2^31.
uint32_t SeparatorIndexOfKey(const Key& key);
Key KeyOfSeparatorIndex(uint32_t robot, uint32_t index);

enum class DgsOrder { kGaussSeidel, kJacobi };

struct DgsParams {
  DgsOrder order = DgsOrder::kGaussSeidel;  ///< Gauss-Seidel (sequential) or Jacobi (parallel)
  double sor_gamma = 1.0;                   ///< successive over-relaxation factor, in (0, 2)
  bool flagged_init = true;          ///< use neighbours' values only once they are initialised
  double rotation_tolerance = 1e-1;  ///< stop the rotation stage when every robot's |dy| is below
                                     ///< (distributed-mapper's default)
  double pose_tolerance = 1e-1;      ///< same for the pose stage
  int max_iterations = 1000;         ///< per stage
  /// Gauss-Newton passes of the pose stage. The paper does one (Choudhary et al. IJRR 2017,
  /// Sec. 4: one Gauss-Newton iteration from the chordal rotations); each further pass
  /// relinearizes every robot at the previous pass's estimate and runs the same distributed
  /// Jacobi/Gauss-Seidel iterations again, approaching the optimum of the objective.
  /// 0 (with `refine`): no pose stage; the refinement starts at the rotation stage's estimate
  /// with zero translations, so its first step solves the pose stage's system, by
  /// preconditioned conjugate gradients instead of Jacobi/Gauss-Seidel sweeps.
  int pose_passes = 1;
  bool refine = false;                       ///< continue to the exact optimum after the two stages
  double refine_relative_tolerance = 1e-10;  ///< stop refining when |dF| / F is below
  int max_refine_steps = 50;                 ///< outer (Newton) steps of the refinement
  double refine_inner_tolerance = 1e-8;      ///< conjugate gradients stop at |r| <= this * |b|
  int max_inner_iterations = 2000;           ///< conjugate-gradient iterations per refinement step
  std::vector<uint32_t> robot_order;         ///< Gauss-Seidel order (default: ascending ids)

  bool IsValid(std::string* why) const;
};

/// YAML keys of the solver settings shared by experiment files and the optimizer component:
/// jacobi, sor_gamma, flagged_init, rotation_tolerance, pose_tolerance, max_iterations,
/// pose_passes, refine, refine_relative_tolerance, max_refine_steps, refine_inner_tolerance,
/// max_inner_iterations.
std::set<std::string> DgsParamKeys();
/// Reads those keys of `node` over the defaults; throws ConfigError naming the field.
DgsParams ReadDgsParams(const ParamNode& node);
/// The same keys as YAML lines, each prefixed by `indent`.
std::string DgsParamsYaml(const DgsParams& params, const std::string& indent);

struct DgsRobotStats {
  uint32_t robot = 0;
  size_t poses = 0;
  size_t separators = 0;  ///< own poses that some neighbour references
  size_t messages_sent = 0;
  size_t bytes_sent = 0;
  size_t payload_bytes = 0;
};

struct DgsSummary {
  bool converged = false;
  std::string message;
  int rotation_iterations = 0;
  int pose_iterations = 0;
  int refine_steps = 0;
  int refine_inner_iterations = 0;
  double two_stage_cost = 0.0;  ///< SE-Sync objective after the two stages
  double final_cost = 0.0;      ///< SE-Sync objective at the end
  double wall_time_s = 0.0;
  size_t messages = 0;
  size_t bytes_sent = 0;
  size_t payload_min_bytes = 0;
  std::vector<DgsRobotStats> robots;
  /// (seconds since start, SE-Sync cost) after each stage and refinement step.
  std::vector<std::pair<double, double>> cost_trace;
};

/// Runs the team's agents in this process; `poses` receives the estimate (indexed like graph
/// variables). The gauge is the first pose of the lowest robot id. Throws ProblemError when a
/// robot has no inter-robot edge or the team's graph is disconnected, ConfigError for bad params.
DgsSummary RunDistributedGaussSeidel(const PoseGraph& graph, const DgsParams& params,
                                     std::vector<Pose3>* poses);

/// Runs the same two stages centralized (exact linear solves): the reference the distributed
/// result is compared with.
std::vector<Pose3> TwoStageCentralized(const PoseGraph& graph);

}  // namespace rendezvous::optimizer
