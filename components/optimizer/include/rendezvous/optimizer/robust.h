// Outlier loop-closure rejection: pairwise consistency maximisation (PCM) on inter-robot loop
// closures and graduated non-convexity with a truncated least-squares loss (GNC-TLS).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "rendezvous/interfaces/pose_graph.h"

namespace rendezvous::optimizer {

enum class RobustMode { kNone, kPcm, kGnc, kPcmGnc };
/// "none", "pcm", "gnc", "pcm+gnc".
std::string ToString(RobustMode mode);
/// Throws ConfigError naming `field` for anything else.
RobustMode RobustModeFromString(const std::string& text, const std::string& field = "robust");
inline bool UsesPcm(RobustMode m) { return m == RobustMode::kPcm || m == RobustMode::kPcmGnc; }
inline bool UsesGnc(RobustMode m) { return m == RobustMode::kGnc || m == RobustMode::kPcmGnc; }

/// Odometry: a factor between two poses of one robot with consecutive indices. Odometry is
/// never rejected; every other factor is a loop closure.
bool IsOdometry(const RelativePoseFactor& factor);
/// The loop closures an outlier stage judges: inter-robot ones only, or every non-odometry one.
bool IsJudgedLoopClosure(const RelativePoseFactor& factor, bool inter_robot_only);

// ---------------------------------------------------------------------------------------------
// Maximum clique

/// `adjacency[v]` lists the neighbours of v (symmetric, no self loops).
using AdjacencyList = std::vector<std::vector<int>>;

struct MaxCliqueResult {
  std::vector<int> members;  ///< sorted vertex ids
  bool exact = false;        ///< branch and bound finished within its budget
  size_t nodes = 0;          ///< branch-and-bound nodes expanded
};

/// Exact maximum clique by branch and bound with a greedy-colouring bound (Tomita and Seki's
/// MCQ, DMTCS 2003), stopped after `node_budget` expanded nodes, in which case the best clique
/// found so far (never smaller than the heuristic's) is returned with exact = false.
MaxCliqueResult MaxClique(const AdjacencyList& adjacency, size_t node_budget);

/// The heuristic of Pattabiraman et al. (Internet Mathematics 2015; the one PCM's
/// reference code uses beyond exact size): from each vertex, grow a clique greedily by the
/// candidate of largest degree; keep the largest. Sorted vertex ids.
std::vector<int> HeuristicMaxClique(const AdjacencyList& adjacency);

// ---------------------------------------------------------------------------------------------
// PCM

struct PcmParams {
  /// Squared Mahalanobis bound of a consistent pair of loop closures: chi-square, 6 degrees of
  /// freedom, probability 0.999 (0.99 = 16.81 rejected an inlier of grid1000_10p).
  double consistency_threshold = 22.46;
  /// Above this many loop closures of one robot pair, only the heuristic clique is computed.
  size_t exact_max_vertices = 1500;
  /// Branch-and-bound nodes at most per robot pair before falling back to the best clique yet.
  size_t node_budget = 2000000;

  bool IsValid(std::string* why) const;
};

struct PcmPairStats {
  uint32_t robot_a = 0;   ///< lower id
  uint32_t robot_b = 0;   ///< higher id
  size_t candidates = 0;  ///< inter-robot loop closures of the pair
  size_t consistent = 0;  ///< consistent pairs (edges of the consistency graph)
  size_t kept = 0;        ///< size of the maximum clique
  size_t unjudged = 0;    ///< pairs counted consistent untested (no odometry path between)
  bool exact = true;      ///< the clique is exact (not heuristic)
  size_t bytes_sent = 0;  ///< robot b -> a: chain poses and covariances; a -> b: decisions
  size_t messages_sent = 0;
};

struct PcmSummary {
  std::vector<bool> rejected;  ///< per factor of the graph
  std::vector<PcmPairStats> pairs;
  size_t bytes_sent = 0;
  size_t messages_sent = 0;
};

/// Mangelson et al., "Pairwise Consistent Measurement Set Maximization for Robust Multi-robot
/// Map Merging", ICRA 2018: for every robot pair, the inter-robot loop closures that form the
/// largest mutually consistent set. Relative poses between a robot's own poses come from its
/// odometry chain with first-order propagated covariances. Throws ConfigError for bad params.
PcmSummary RunPcm(const PoseGraph& graph, const PcmParams& params = {});

/// Squared Mahalanobis norm of the loop z_ik (+) x_kl (+) z_lj^-1 (+) x_ji closed by two loop
/// closures between robots a and b (Mangelson et al. ICRA 2018, the pairwise consistency
/// metric; section number recalled, not checked against the paper text): z1 = T_a_i
/// b_j and z2 = T_a_k b_l with covariances C1, C2 (tangent order x y z rx ry rz, right
/// perturbation), x_a_ik = T_a_i a_k and x_b_lj = T_b_l b_j with covariances Ca, Cb.
double PairwiseMahalanobis(const Pose3& z1, const Matrix6& C1, const Pose3& z2, const Matrix6& C2,
                           const Pose3& x_a_ik, const Matrix6& Ca, const Pose3& x_b_lj,
                           const Matrix6& Cb);

// ---------------------------------------------------------------------------------------------
// GNC-TLS

struct GncParams {
  /// c^2 of the truncated least-squares loss in units of one factor's chordal cost (for an
  /// isotropic factor close to its squared Mahalanobis error): chi-square, 6 degrees of freedom,
  /// probability 0.999 (0.99 = 16.81 rejected 1-2 inliers of each grid1000 outlier graph).
  double noise_bound_sq = 22.46;
  double mu_factor = 1.4;          ///< mu <- mu * factor each outer iteration (Yang et al.)
  int max_outer_iterations = 100;  ///< GNC outer iterations at most
  double cost_tolerance = 1e-6;    ///< stop when sum w r^2 changes by less (relative)
  double weight_tolerance = 1e-6;  ///< weights within this of 0 or 1 count as binary
  /// Weight of a factor given to the inner solver instead of 0: keeps every robot connected
  /// (the distributed solver needs an inter-robot edge per robot); negligible in the cost.
  double solve_weight_floor = 1e-6;

  bool IsValid(std::string* why) const;
};

struct GncSummary {
  std::vector<double> weights;  ///< per factor; 1 for factors GNC does not judge
  std::vector<bool> rejected;   ///< weight below 0.5
  int outer_iterations = 0;
  double final_mu = 0.0;
  bool converged = false;  ///< weights binary or sum w r^2 converged before the limit
  std::string message;
};

/// TLS weight of the GNC-TLS weight update (Yang, Antonante, Tzoumas, Carlone, RA-L 2020, the
/// proposition on GNC-TLS in the section on GNC; section and equation numbers recalled, not
/// checked: no paper text is in ../shared/papers): 1 for r^2 <= mu/(mu+1) c^2, 0 for
/// r^2 >= (mu+1)/mu c^2, c sqrt(mu(mu+1))/|r| - mu between.
double TlsWeight(double r_sq, double mu, double c_sq);
/// Initial mu = c^2 / (2 r_max^2 - c^2) (Yang et al., same proposition's initialisation);
/// <= 0 when every residual is inside the bound (nothing to reject).
double TlsInitialMu(double r_max_sq, double c_sq);

/// The graph with each factor's information, tau and kappa scaled by max(weight, floor).
PoseGraph WeightedGraph(const PoseGraph& graph, const std::vector<double>& weights, double floor);

/// Solves the weighted problem from the estimate in `poses` (resized/initialised by the solver
/// on the first call when empty).
using WeightedSolveFn = std::function<void(const PoseGraph& weighted, std::vector<Pose3>* poses)>;
/// Squared residual (one factor's chordal cost) of every factor at `poses`.
using ResidualsFn = std::function<std::vector<double>(const std::vector<Pose3>& poses)>;

/// GNC-TLS (Yang et al. RA-L 2020, Alg. 1): solve with all weights 1, then alternate weight
/// updates (TlsWeight) and weighted solves while mu grows geometrically, until the weights are
/// binary or sum w r^2 converges. Only factors with `judged[k]` get weights; the rest keep 1.
/// `poses` receives the last weighted solve's estimate.
GncSummary RunGnc(const PoseGraph& graph, const std::vector<bool>& judged, const GncParams& params,
                  const WeightedSolveFn& solve, const ResidualsFn& residuals,
                  std::vector<Pose3>* poses);

/// Chordal cost of every factor at `poses`, computed centrally.
std::vector<double> FactorChordalCosts(const PoseGraph& graph, const std::vector<Pose3>& poses);

/// The same, computed the distributed way: every robot evaluates the factors it owns (those
/// whose `from` is its pose) from its own poses and the separator poses its neighbours sent
/// (12 doubles each). Counts what is exchanged into `*bytes` and `*messages`.
std::vector<double> FactorChordalCostsByRobot(const PoseGraph& graph,
                                              const std::vector<Pose3>& poses, size_t* bytes,
                                              size_t* messages);

/// The graph without the factors flagged in `drop`; when that would disconnect it, the dropped
/// factors stay with weight `floor` instead (their cost is then negligible but not zero).
PoseGraph WithoutFactors(const PoseGraph& graph, const std::vector<bool>& drop, double floor,
                         bool* kept_with_floor);

}  // namespace rendezvous::optimizer
