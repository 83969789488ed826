// Object-map metrics (see object_metrics.h).
#include "rendezvous/eval/object_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rendezvous/interfaces/assignment.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::eval {

bool ObjectMatchParams::IsValid(std::string* why) const {
  if (!(gate_m >= 0.0) || std::isinf(gate_m)) {
    if (why) *why = "gate_m must be finite and >= 0 (m)";
    return false;
  }
  return true;
}

ObjectMatch MatchObjects(const std::vector<ClassifiedPoint>& mapped,
                         const std::vector<ClassifiedPoint>& truth,
                         const ObjectMatchParams& params) {
  std::string why;
  if (!params.IsValid(&why)) throw ConfigError("object_match.gate_m", why);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd distance(mapped.size(), truth.size());
  for (size_t i = 0; i < mapped.size(); ++i) {
    for (size_t j = 0; j < truth.size(); ++j) {
      distance(i, j) =
          mapped[i].class_id == truth[j].class_id ? (mapped[i].p - truth[j].p).norm() : kInf;
    }
  }
  AssignmentParams ap;
  ap.max_cost = params.gate_m;
  const Assignment a = SolveAssignment(distance, ap);
  ObjectMatch out;
  out.truth_of_mapped = a.col_of_row;
  out.error_m.assign(mapped.size(), kInf);
  double sum_sq = 0.0;
  for (size_t i = 0; i < mapped.size(); ++i) {
    if (a.col_of_row[i] >= 0) {
      out.error_m[i] = distance(i, a.col_of_row[i]);
      sum_sq += out.error_m[i] * out.error_m[i];
    } else if (!truth.empty()) {
      out.error_m[i] = distance.row(i).minCoeff();
    }
  }
  out.matched = a.pairs.size();
  if (out.matched) out.rmse_m = std::sqrt(sum_sq / static_cast<double>(out.matched));
  if (!mapped.empty()) out.precision = static_cast<double>(out.matched) / mapped.size();
  if (!truth.empty()) out.recall = static_cast<double>(out.matched) / truth.size();
  return out;
}

}  // namespace rendezvous::eval
