// The two objectives the solvers minimise, evaluated on any estimate of a pose graph.
#pragma once

#include <string>
#include <vector>

#include "rendezvous/interfaces/pose_graph.h"

namespace rendezvous::optimizer {

enum class Objective {
  /// SE-Sync / Distributed Gauss-Seidel objective (Rosen et al. IJRR 2019 Problem 1; Choudhary
  /// et al. IJRR 2017 Eq. 6): sum kappa ||R_j - R_i R_ij||_F^2 + tau ||t_j - t_i - R_i t_ij||^2.
  kChordal,
  /// g2o's chi-square with full information: e = (R_ij^T (R_i^T (t_j - t_i) - t_ij),
  /// Log(R_ij^T R_i^T R_j)), cost sum e^T Omega e.
  kGeodesic,
};

std::string ToString(Objective objective);
/// "chordal" or "geodesic"; throws ConfigError naming `field` otherwise.
Objective ObjectiveFromString(const std::string& text, const std::string& field = "objective");

/// SE-Sync objective F of `poses` (indexed like graph variables). Each factor counts once.
double ChordalCost(const PoseGraph& graph, const std::vector<Pose3>& poses);
/// g2o geodesic chi-square of `poses`.
double GeodesicCost(const PoseGraph& graph, const std::vector<Pose3>& poses);
double Cost(Objective objective, const PoseGraph& graph, const std::vector<Pose3>& poses);

}  // namespace rendezvous::optimizer
