#include "rendezvous/optimizer/objective.h"

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/optimizer/linearization.h"

namespace rendezvous::optimizer {

std::string ToString(Objective objective) {
  return objective == Objective::kChordal ? "chordal" : "geodesic";
}

Objective ObjectiveFromString(const std::string& text, const std::string& field) {
  if (text == "chordal") return Objective::kChordal;
  if (text == "geodesic") return Objective::kGeodesic;
  throw ConfigError(field, "unknown objective '" + text + "' (expected chordal or geodesic)");
}

double Cost(Objective objective, const PoseGraph& graph, const std::vector<Pose3>& poses) {
  double cost = 0.0;
  for (const auto& f : graph.factors()) {
    cost += Residual(objective, f, poses[graph.IndexOf(f.from)], poses[graph.IndexOf(f.to)])
                .squaredNorm();
  }
  return cost;
}

double ChordalCost(const PoseGraph& graph, const std::vector<Pose3>& poses) {
  return Cost(Objective::kChordal, graph, poses);
}

double GeodesicCost(const PoseGraph& graph, const std::vector<Pose3>& poses) {
  return Cost(Objective::kGeodesic, graph, poses);
}

}  // namespace rendezvous::optimizer
