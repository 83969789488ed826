#include "rendezvous/optimizer/local_map_alignment.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <unordered_map>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/pose_graph.h"
#include "rendezvous/interfaces/so3.h"
#include "rendezvous/optimizer/consensus.h"
#include "rendezvous/optimizer/linearization.h"

namespace rendezvous::optimizer {
namespace {

// A rotation that drifted further than this from SO(3) is bad input, not rounding.
constexpr double kRotationTolerance = 1e-6;
// Refine-and-recollect rounds of AlignLocalMaps; the set is usually stable after two.
constexpr int kMaxRefineRounds = 10;

void CheckAlignmentPose(const Pose3& T, const std::string& what) {
  if (!T.R.allFinite() || !T.t.allFinite()) throw ValueError(what + ": pose is not finite");
  if (so3::OrthonormalityError(T.R) > kRotationTolerance)
    throw ValueError(what + ": rotation is not orthonormal");
}

std::unordered_map<uint64_t, size_t> IndexLocalMapNodes(const LocalMap& map,
                                                        const std::string& name) {
  std::unordered_map<uint64_t, size_t> index;
  for (size_t i = 0; i < map.nodes.size(); ++i) {
    const LocalMapNode& n = map.nodes[i];
    const std::string what = "local map " + name + " node " + std::to_string(n.index);
    CheckAlignmentPose(n.T_odom_node, what);
    if (!index.emplace(n.index, i).second) throw ValueError(what + ": listed twice");
  }
  return index;
}

// A candidate with its two nodes looked up, as the factor x_a -> x_b whose error is scored.
struct AlignmentTerm {
  const Pose3* x_a;
  const Pose3* x_b;
  RelativePoseFactor factor;
};

// Geodesic chi-square of term k when B's frame sits at T_a_b in A's frame (objective.h,
// Objective::kGeodesic: the g2o error of the measured T_a_b against x_a^-1 T_a_b x_b).
double TermChi2(const AlignmentTerm& term, const Pose3& T_a_b) {
  return FactorCost(Objective::kGeodesic, term.factor, *term.x_a, T_a_b * *term.x_b);
}

ConsensusSet ConsistentTerms(const std::vector<AlignmentTerm>& terms, const Pose3& T_a_b,
                             double max_chi2) {
  ConsensusSet set;
  for (size_t k = 0; k < terms.size(); ++k) {
    const double chi2 = TermChi2(terms[k], T_a_b);
    if (chi2 <= max_chi2) {
      set.inliers.push_back(k);
      set.cost += chi2;
    }
  }
  return set;
}

double SummedChi2(const std::vector<AlignmentTerm>& terms, const std::vector<size_t>& which,
                  const Pose3& T_a_b) {
  double sum = 0.0;
  for (size_t k : which) sum += TermChi2(terms[k], T_a_b);
  return sum;
}

// Gauss-Newton on T_a_b (retraction t + dt, R Exp(dtheta)) minimising the summed chi-square of
// `which`. x_b' = T_a_b x_b moves by dt - R_ab [t_b]x dtheta in translation and by
// R_b^T dtheta in rotation, which chains LinearizeGeodesic's Jacobian of the `to` pose.
// A step that does not lower the cost ends the iteration.
Pose3 RefineAlignment(const std::vector<AlignmentTerm>& terms, const std::vector<size_t>& which,
                      Pose3 T_a_b, int iterations) {
  double cost = SummedChi2(terms, which, T_a_b);
  for (int it = 0; it < iterations; ++it) {
    Matrix6 H = Matrix6::Zero();
    Vector6 g = Vector6::Zero();
    for (size_t k : which) {
      const AlignmentTerm& term = terms[k];
      FactorLinearization<6> lin;
      LinearizeGeodesic(term.factor, *term.x_a, T_a_b * *term.x_b, &lin);
      Matrix6 J_xb_T = Matrix6::Identity();
      J_xb_T.topRightCorner<3, 3>() = -T_a_b.R * so3::Hat(term.x_b->t);
      J_xb_T.bottomRightCorner<3, 3>() = term.x_b->R.transpose();
      const Matrix6 J = lin.J_j * J_xb_T;
      H += J.transpose() * J;
      g += J.transpose() * lin.r;
    }
    const Vector6 delta = H.ldlt().solve(-g);
    if (!delta.allFinite()) break;
    const Pose3 next = Retract(T_a_b, delta);
    const double next_cost = SummedChi2(terms, which, next);
    if (!(next_cost < cost)) break;
    T_a_b = next;
    cost = next_cost;
    if (delta.norm() < 1e-12) break;
  }
  return T_a_b;
}

std::string CandidateName(size_t k, const CandidateEdge& edge) {
  return "candidate " + std::to_string(k) + " (a " + std::to_string(edge.a) + " -> b " +
         std::to_string(edge.b) + ")";
}

}  // namespace

std::string ToString(LocalMapAlignmentTermination termination) {
  switch (termination) {
    case LocalMapAlignmentTermination::kAligned:
      return "aligned";
    case LocalMapAlignmentTermination::kNoCandidates:
      return "no_candidates";
    case LocalMapAlignmentTermination::kTooFewInliers:
      return "too_few_inliers";
  }
  return "unknown";
}

bool LocalMapAlignmentParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(inlier_chi2 > 0) || !std::isfinite(inlier_chi2))
    return fail("inlier_chi2 must be finite and > 0");
  if (min_inliers < 1) return fail("min_inliers must be >= 1");
  if (refine_iterations < 0) return fail("refine_iterations must be >= 0");
  if (max_outlier_marks < 1) return fail("max_outlier_marks must be >= 1");
  return true;
}

LocalMapAlignmentParams LocalMapAlignmentParams::FromParams(const ParamNode& n) {
  n.RequireOnlyKeys({"inlier_chi2", "min_inliers", "refine_iterations", "max_outlier_marks"});
  LocalMapAlignmentParams p;
  p.inlier_chi2 = n.GetDouble("inlier_chi2", p.inlier_chi2);
  p.min_inliers = static_cast<int>(n.GetInt("min_inliers", p.min_inliers));
  p.refine_iterations = static_cast<int>(n.GetInt("refine_iterations", p.refine_iterations));
  p.max_outlier_marks = static_cast<int>(n.GetInt("max_outlier_marks", p.max_outlier_marks));
  std::string why;
  if (!p.IsValid(&why)) throw ConfigError(n.Where(), why);
  return p;
}

void CheckCandidateEdge(const CandidateEdge& edge, const std::string& name) {
  CheckAlignmentPose(edge.T_a_b, name);
  if (!edge.information.allFinite()) throw ValueError(name + ": information is not finite");
  const double asymmetry = (edge.information - edge.information.transpose()).cwiseAbs().maxCoeff();
  if (asymmetry > 1e-9 * edge.information.cwiseAbs().maxCoeff() ||
      edge.information.llt().info() != Eigen::Success)
    throw ValueError(name + ": information is not symmetric positive definite");
}

LocalMapAlignment AlignLocalMaps(const LocalMap& a, const LocalMap& b,
                                 const std::vector<CandidateEdge>& candidates,
                                 const LocalMapAlignmentParams& params) {
  std::string why;
  if (!params.IsValid(&why)) throw ConfigError("local_map_alignment", why);
  const auto index_a = IndexLocalMapNodes(a, "a");
  const auto index_b = IndexLocalMapNodes(b, "b");
  std::vector<AlignmentTerm> terms;
  terms.reserve(candidates.size());
  for (size_t k = 0; k < candidates.size(); ++k) {
    const CandidateEdge& c = candidates[k];
    const std::string name = CandidateName(k, c);
    CheckCandidateEdge(c, name);
    const auto ia = index_a.find(c.a);
    if (ia == index_a.end())
      throw ValueError(name + ": node " + std::to_string(c.a) + " is not in local map a");
    const auto ib = index_b.find(c.b);
    if (ib == index_b.end())
      throw ValueError(name + ": node " + std::to_string(c.b) + " is not in local map b");
    AlignmentTerm term{&a.nodes[ia->second].T_odom_node, &b.nodes[ib->second].T_odom_node, {}};
    term.factor.T_from_to = c.T_a_b;
    term.factor.information = c.information;
    terms.push_back(term);
  }

  LocalMapAlignment out;
  if (terms.empty()) {
    out.message = "no candidate edges";
    return out;
  }
  // Lazaro et al. Sec. IV-C: the transformation that makes candidate c exact,
  // x_a z_c = T_a_b x_b, is a hypothesis; its score is the set of candidates it makes
  // consistent (Fig. 5).
  ConsensusSearch<Pose3> search(
      [&](const Pose3& T) { return ConsistentTerms(terms, T, params.inlier_chi2); });
  for (const AlignmentTerm& term : terms)
    search.Consider(*term.x_a * term.factor.T_from_to * term.x_b->Inverse());
  out.hypotheses = search.considered();

  // Refine on the consensus set and collect it again until it stops changing: a hypothesis
  // carries the noise of its one candidate, which its lever arm magnifies at distant nodes, so
  // the refined transform can explain candidates the hypothesis could not. A refinement that
  // loses inliers is not taken.
  Pose3 T = search.best();
  ConsensusSet set = search.best_set();
  for (int round = 0; round < kMaxRefineRounds && params.refine_iterations > 0; ++round) {
    const Pose3 refined = RefineAlignment(terms, set.inliers, T, params.refine_iterations);
    ConsensusSet again = ConsistentTerms(terms, refined, params.inlier_chi2);
    if (again.inliers.size() < set.inliers.size()) break;
    const bool same = again.inliers == set.inliers;
    T = refined;
    set = std::move(again);
    if (same) break;
  }

  out.T_a_b = T;
  out.inliers = set.inliers;
  out.inlier_chi2 = set.cost;
  for (size_t k = 0, next = 0; k < terms.size(); ++k) {
    if (next < set.inliers.size() && set.inliers[next] == k) {
      ++next;
    } else {
      out.outliers.push_back(k);
    }
  }
  if (static_cast<int>(set.inliers.size()) < params.min_inliers) {
    out.termination = LocalMapAlignmentTermination::kTooFewInliers;
    out.message = "best hypothesis explains " + std::to_string(set.inliers.size()) + " of " +
                  std::to_string(terms.size()) + " candidates, " +
                  std::to_string(params.min_inliers) + " needed";
    return out;
  }
  out.termination = LocalMapAlignmentTermination::kAligned;
  return out;
}

}  // namespace rendezvous::optimizer
