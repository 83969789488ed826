#include "rendezvous/optimizer/local_map_alignment.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <utility>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/pose_graph.h"
#include "rendezvous/interfaces/so3.h"
#include "rendezvous/optimizer/condensed.h"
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

// Sets *uncertain when some node carries a non-zero covariance.
std::unordered_map<uint64_t, size_t> IndexLocalMapNodes(const LocalMap& map,
                                                        const std::string& name, bool* uncertain) {
  std::unordered_map<uint64_t, size_t> index;
  const Eigen::MatrixXd& joint = map.joint_covariance;
  const bool has_joint = joint.size() > 0;
  const Eigen::Index n = static_cast<Eigen::Index>(map.nodes.size());
  if (has_joint && (joint.rows() != 6 * n || joint.cols() != 6 * n)) {
    throw ValueError("local map " + name + ": joint covariance is " + std::to_string(joint.rows()) +
                     " x " + std::to_string(joint.cols()) + " for " + std::to_string(n) + " nodes");
  }
  for (size_t i = 0; i < map.nodes.size(); ++i) {
    const LocalMapNode& node = map.nodes[i];
    const std::string what = "local map " + name + " node " + std::to_string(node.index);
    CheckAlignmentPose(node.T_odom_node, what);
    if (has_joint) {
      const auto rows = joint.middleRows(6 * static_cast<Eigen::Index>(i), 6);
      if (!rows.allFinite()) throw ValueError(what + ": joint covariance is not finite");
      CheckNodeCovariance(rows.middleCols<6>(6 * static_cast<Eigen::Index>(i)), what);
    } else {
      CheckNodeCovariance(node.covariance, what);
      if (!node.covariance.isZero(0.0)) *uncertain = true;
    }
    if (!index.emplace(node.index, i).second) throw ValueError(what + ": listed twice");
  }
  if (has_joint) {
    const double scale = joint.cwiseAbs().maxCoeff();
    const double asymmetry = (joint - joint.transpose()).cwiseAbs().maxCoeff();
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(joint);
    if (asymmetry > 1e-9 * scale || ldlt.info() != Eigen::Success ||
        (n > 0 && ldlt.vectorD().minCoeff() < -1e-9 * scale)) {
      throw ValueError("local map " + name +
                       ": joint covariance is not symmetric positive semi-definite");
    }
    if (scale > 0) *uncertain = true;
  }
  return index;
}

// Covariance blocks of one local map: the joint's, or the nodes' marginals with zero cross
// blocks (a node is one variable, so Block(i, i) is its marginal either way).
Matrix6 CovarianceBlock(const LocalMap& map, size_t i, size_t j) {
  if (map.joint_covariance.size() > 0) {
    return map.joint_covariance.block<6, 6>(6 * static_cast<Eigen::Index>(i),
                                            6 * static_cast<Eigen::Index>(j));
  }
  return i == j ? map.nodes[i].covariance : Matrix6::Zero();
}

// A candidate with its two nodes looked up, as the factor x_a -> x_b whose error is scored.
struct AlignmentTerm {
  size_t node_a;  // positions in the local maps
  size_t node_b;
  const Pose3* x_a;
  const Pose3* x_b;
  RelativePoseFactor factor;
  Matrix6 covariance;  // information^-1
};

// A hypothesis of Sec. IV-C and the candidate whose nodes it is held to.
struct PivotedHypothesis {
  size_t pivot = 0;
  Pose3 T_a_b;
};

// [J_k J_c] P [J_k J_c]^T for the nodes at positions k and c of one map (see AlignLocalMaps).
Matrix6 PropagateNodes(const LocalMap& map, size_t k, size_t c, const Matrix6& J_k,
                       const Matrix6& J_c) {
  const Matrix6 cross = J_k * CovarianceBlock(map, k, c) * J_c.transpose();
  return J_k * CovarianceBlock(map, k, k) * J_k.transpose() +
         J_c * CovarianceBlock(map, c, c) * J_c.transpose() + cross + cross.transpose();
}

// Geodesic chi-square of term k when B's frame sits at T_a_b in A's frame (objective.h,
// Objective::kGeodesic: the g2o error of the measured T_a_b against x_a^-1 T_a_b x_b).
double TermChi2(const AlignmentTerm& term, const Pose3& T_a_b) {
  return FactorCost(Objective::kGeodesic, term.factor, *term.x_a, T_a_b * *term.x_b);
}

// Chi-square of term k at T_a_b pivoted at term p, and the information it was taken with: the
// candidate's own without map uncertainty, else S^-1 of AlignLocalMaps' propagation.
double PivotedChi2(const LocalMap& a, const LocalMap& b, const AlignmentTerm& k,
                   const AlignmentTerm& p, const Pose3& T_a_b, bool uncertain,
                   Matrix6* information) {
  if (!uncertain) {
    *information = k.factor.information;
    return TermChi2(k, T_a_b);
  }
  PivotedErrorJacobians J;
  const Vector6 e = PivotedError(k.factor.T_from_to, *k.x_a, *k.x_b, T_a_b, *p.x_a, *p.x_b, &J);
  Matrix6 S = k.covariance + PropagateNodes(a, k.node_a, p.node_a, J.J_ak, J.J_ac) +
              PropagateNodes(b, k.node_b, p.node_b, J.J_bk, J.J_bc);
  S = 0.5 * (S + S.transpose()).eval();
  // S >= Sigma_k, which is positive definite, so the solve is safe.
  *information = S.ldlt().solve(Matrix6::Identity());
  *information = 0.5 * (*information + information->transpose()).eval();
  return e.dot(*information * e);
}

// The consistent set of the hypothesis; `informations` (when given) receives every term's
// information of PivotedChi2.
ConsensusSet ConsistentTerms(const LocalMap& a, const LocalMap& b,
                             const std::vector<AlignmentTerm>& terms, const PivotedHypothesis& h,
                             bool uncertain, double max_chi2,
                             std::vector<Matrix6>* informations = nullptr) {
  ConsensusSet set;
  if (informations) informations->resize(terms.size());
  Matrix6 information;
  for (size_t k = 0; k < terms.size(); ++k) {
    const double chi2 =
        PivotedChi2(a, b, terms[k], terms[h.pivot], h.T_a_b, uncertain, &information);
    if (informations) (*informations)[k] = information;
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
  if (max_hypotheses < 0) return fail("max_hypotheses must be >= 0");
  return true;
}

LocalMapAlignmentParams LocalMapAlignmentParams::FromParams(const ParamNode& n) {
  n.RequireOnlyKeys(
      {"inlier_chi2", "min_inliers", "refine_iterations", "max_outlier_marks", "max_hypotheses"});
  LocalMapAlignmentParams p;
  p.inlier_chi2 = n.GetDouble("inlier_chi2", p.inlier_chi2);
  p.min_inliers = static_cast<int>(n.GetInt("min_inliers", p.min_inliers));
  p.refine_iterations = static_cast<int>(n.GetInt("refine_iterations", p.refine_iterations));
  p.max_outlier_marks = static_cast<int>(n.GetInt("max_outlier_marks", p.max_outlier_marks));
  p.max_hypotheses = static_cast<int>(n.GetInt("max_hypotheses", p.max_hypotheses));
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

void CheckNodeCovariance(const Matrix6& covariance, const std::string& name) {
  if (!covariance.allFinite()) throw ValueError(name + ": covariance is not finite");
  const double scale = covariance.cwiseAbs().maxCoeff();
  const double asymmetry = (covariance - covariance.transpose()).cwiseAbs().maxCoeff();
  bool ok = asymmetry <= 1e-9 * scale;
  if (ok && scale > 0) {
    const Eigen::SelfAdjointEigenSolver<Matrix6> eigen(covariance, Eigen::EigenvaluesOnly);
    ok = eigen.eigenvalues().minCoeff() >= -1e-9 * scale;
  }
  if (!ok) throw ValueError(name + ": covariance is not symmetric positive semi-definite");
}

Vector6 PivotedError(const Pose3& z_k, const Pose3& x_ak, const Pose3& x_bk, const Pose3& T_a_b,
                     const Pose3& x_ac, const Pose3& x_bc, PivotedErrorJacobians* jacobians) {
  // h = x_ak^-1 y with y = T x_bk and T = x_ac Z x_bc^-1. LinearizeGeodesic with unit
  // information gives e and its Jacobians wrt x_ak and y; the rest is the chain rule through
  // the retraction (t <- t + dt, R <- R Exp(dtheta)):
  //   y(x_bk):  dt_y = R_T dt,                     dtheta_y = dtheta
  //   y(T):     dt_y = dt - R_T [t_bk]x dtheta,    dtheta_y = R_bk^T dtheta
  //   T(x_ac), M = Z x_bc^-1:  dt_T = dt - R_ac [t_M]x dtheta,  dtheta_T = R_M^T dtheta
  //   T(x_bc), N = x_ac Z:     dt_T = -R_T dt - R_N [R_bc^T t_bc]x dtheta,
  //                            dtheta_T = -R_bc dtheta
  const Pose3 y = T_a_b * x_bk;
  RelativePoseFactor factor;
  factor.T_from_to = z_k;
  factor.information = Matrix6::Identity();
  FactorLinearization<6> lin;
  LinearizeGeodesic(factor, x_ak, y, &lin);
  if (jacobians) {
    const Pose3 Z = x_ac.Inverse() * T_a_b * x_bc;
    const Pose3 M = Z * x_bc.Inverse();
    const Pose3 N = x_ac * Z;
    Matrix6 y_xbk = Matrix6::Identity();
    y_xbk.topLeftCorner<3, 3>() = T_a_b.R;
    Matrix6 y_T = Matrix6::Identity();
    y_T.topRightCorner<3, 3>() = -T_a_b.R * so3::Hat(x_bk.t);
    y_T.bottomRightCorner<3, 3>() = x_bk.R.transpose();
    Matrix6 T_xac = Matrix6::Identity();
    T_xac.topRightCorner<3, 3>() = -x_ac.R * so3::Hat(M.t);
    T_xac.bottomRightCorner<3, 3>() = M.R.transpose();
    Matrix6 T_xbc = Matrix6::Zero();
    T_xbc.topLeftCorner<3, 3>() = -T_a_b.R;
    T_xbc.topRightCorner<3, 3>() = -N.R * so3::Hat(x_bc.R.transpose() * x_bc.t);
    T_xbc.bottomRightCorner<3, 3>() = -x_bc.R;
    const Matrix6 e_T = lin.J_j * y_T;
    jacobians->J_ak = lin.J_i;
    jacobians->J_bk = lin.J_j * y_xbk;
    jacobians->J_ac = e_T * T_xac;
    jacobians->J_bc = e_T * T_xbc;
  }
  return lin.r;
}

LocalMap LocalMapFromGraph(const PoseGraph& graph, const std::vector<Pose3>& estimate,
                           const std::vector<Key>& nodes, const Key& anchor, bool joint) {
  const std::string what = "LocalMapFromGraph: ";
  if (!graph.HasVariable(anchor))
    throw ValueError(what + "anchor " + anchor.ToString() + " is not in the graph");
  std::vector<size_t> variables;
  variables.reserve(nodes.size());
  for (const Key& key : nodes) {
    if (!graph.HasVariable(key))
      throw ValueError(what + "node " + key.ToString() + " is not in the graph");
    if (key.kind != KeyKind::kPose)
      throw ValueError(what + "node " + key.ToString() + " is not a pose");
    if (key.robot_id != nodes[0].robot_id) {
      throw ValueError(what + "node " + key.ToString() + " is not robot " +
                       std::to_string(nodes[0].robot_id) + "'s");
    }
    variables.push_back(graph.IndexOf(key));
  }
  LocalMap map;
  if (nodes.empty()) return map;
  const MarginalCovariances marginals(graph, estimate, graph.IndexOf(anchor));
  Eigen::MatrixXd covariance = marginals.Joint(variables);
  covariance = 0.5 * (covariance + covariance.transpose()).eval();
  for (size_t i = 0; i < nodes.size(); ++i) {
    LocalMapNode node;
    node.index = nodes[i].index;
    node.T_odom_node = estimate[variables[i]];
    node.covariance = covariance.block<6, 6>(6 * i, 6 * i);
    map.nodes.push_back(node);
  }
  if (joint) map.joint_covariance = std::move(covariance);
  return map;
}

LocalMapAlignment AlignLocalMaps(const LocalMap& a, const LocalMap& b,
                                 const std::vector<CandidateEdge>& candidates,
                                 const LocalMapAlignmentParams& params) {
  std::string why;
  if (!params.IsValid(&why)) throw ConfigError("local_map_alignment", why);
  bool uncertain = false;
  const auto index_a = IndexLocalMapNodes(a, "a", &uncertain);
  const auto index_b = IndexLocalMapNodes(b, "b", &uncertain);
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
    AlignmentTerm term{ia->second,
                       ib->second,
                       &a.nodes[ia->second].T_odom_node,
                       &b.nodes[ib->second].T_odom_node,
                       {},
                       Matrix6::Zero()};
    term.factor.T_from_to = c.T_a_b;
    term.factor.information = c.information;
    if (uncertain) {
      term.covariance = c.information.ldlt().solve(Matrix6::Identity());
      term.covariance = 0.5 * (term.covariance + term.covariance.transpose()).eval();
    }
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
  ConsensusSearch<PivotedHypothesis> search([&](const PivotedHypothesis& h) {
    return ConsistentTerms(a, b, terms, h, uncertain, params.inlier_chi2);
  });
  const size_t cap = static_cast<size_t>(params.max_hypotheses);
  const size_t stride = cap == 0 ? 1 : std::max<size_t>(1, (terms.size() + cap - 1) / cap);
  for (size_t c = 0; c < terms.size(); c += stride) {
    const AlignmentTerm& term = terms[c];
    search.Consider({c, *term.x_a * term.factor.T_from_to * term.x_b->Inverse()});
  }
  out.hypotheses = search.considered();

  // Refine on the consensus set and collect it again until it stops changing: a hypothesis
  // carries the noise of its one candidate, which its lever arm magnifies at distant nodes, so
  // the refined transform can explain candidates the hypothesis could not. A refinement that
  // loses inliers is not taken. With map uncertainty each inlier is weighed by the information
  // of its consistency test, and the refined transform stays pivoted at the winning candidate.
  PivotedHypothesis h = search.best();
  std::vector<Matrix6> informations;
  ConsensusSet set = ConsistentTerms(a, b, terms, h, uncertain, params.inlier_chi2, &informations);
  std::vector<AlignmentTerm> weighted = terms;
  for (int round = 0; round < kMaxRefineRounds && params.refine_iterations > 0; ++round) {
    for (size_t k = 0; k < terms.size(); ++k) weighted[k].factor.information = informations[k];
    PivotedHypothesis refined = h;
    refined.T_a_b = RefineAlignment(weighted, set.inliers, h.T_a_b, params.refine_iterations);
    std::vector<Matrix6> again_informations;
    ConsensusSet again =
        ConsistentTerms(a, b, terms, refined, uncertain, params.inlier_chi2, &again_informations);
    if (again.inliers.size() < set.inliers.size()) break;
    const bool same = again.inliers == set.inliers;
    h = refined;
    set = std::move(again);
    informations = std::move(again_informations);
    if (same) break;
  }

  out.T_a_b = h.T_a_b;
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
