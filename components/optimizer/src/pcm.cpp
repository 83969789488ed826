// Pairwise consistency maximisation (Mangelson et al. ICRA 2018) on inter-robot loop closures.
#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <unordered_map>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/optimizer/robust.h"

namespace rendezvous::optimizer {

bool PcmParams::IsValid(std::string* why) const {
  std::ostringstream s;
  if (!(consistency_threshold > 0)) s << "consistency_threshold must be > 0; ";
  if (node_budget < 1) s << "node_budget must be >= 1; ";
  if (why) *why = s.str();
  return s.str().empty();
}

bool IsOdometry(const RelativePoseFactor& f) {
  if (f.from.kind != KeyKind::kPose || f.to.kind != KeyKind::kPose) return false;
  if (f.from.robot_id != f.to.robot_id) return false;
  return f.from.index + 1 == f.to.index || f.to.index + 1 == f.from.index;
}

bool IsJudgedLoopClosure(const RelativePoseFactor& f, bool inter_robot_only) {
  return inter_robot_only ? f.IsInterRobot() : !IsOdometry(f);
}

double PairwiseMahalanobis(const Pose3& z1, const Matrix6& C1, const Pose3& z2, const Matrix6& C2,
                           const Pose3& x_a_ik, const Matrix6& Ca, const Pose3& x_b_lj,
                           const Matrix6& Cb) {
  // Mangelson et al. ICRA 2018 (pairwise consistency metric): the loop a_i -> a_k -> b_l -> b_j ->
  // a_i, E = x_ik z_kl x_lj z_ij^-1, is the identity for two consistent measurements; the test is
  // ||Log(E)||^2 in the metric of its first-order covariance against a chi-square bound.
  // With right perturbations, (A e^a)(B e^b)(C e^c)(D e^d) = ABCD e^xi with
  // xi = Ad((BCD)^-1) a + Ad((CD)^-1) b + Ad(D^-1) c + d, and (z e^n)^-1 = z^-1 e^(-Ad(z) n).
  const Pose3 D = z1.Inverse();
  const Pose3 CD = x_b_lj * D;
  const Pose3 BCD = z2 * CD;
  const Pose3 E = x_a_ik * BCD;
  const Matrix6 Ja = se3::Adjoint(BCD.Inverse());
  const Matrix6 Jb = se3::Adjoint(CD.Inverse());
  const Matrix6 Jc = se3::Adjoint(D.Inverse());
  const Matrix6 Jd = se3::Adjoint(z1);
  const Matrix6 cov = Ja * Ca * Ja.transpose() + Jb * C2 * Jb.transpose() +
                      Jc * Cb * Jc.transpose() + Jd * C1 * Jd.transpose();
  const Vector6 e = se3::Log(E);
  const Eigen::LDLT<Matrix6> ldlt(cov);
  if (ldlt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  return e.dot(ldlt.solve(e));
}

namespace {

// A pose on its robot's odometry chain: the segment of consecutive indices joined by odometry
// it lies on, its pose P in the frame of the segment's first pose, and the accumulated
// S = sum_e Ad(P_{e+1}) Sigma_e Ad(P_{e+1})^T over the chain's edges before it, so that the
// relative pose of k to l has covariance Ad(P_l^-1) (S_l - S_k) Ad(P_l^-1)^T (first-order
// propagation of the odometry noise along the chain, l after k).
struct PcmChainNode {
  int segment = -1;
  Pose3 P;
  Matrix6 S = Matrix6::Zero();
};

Matrix6 PcmCovariance(const RelativePoseFactor& f) {
  Matrix6 cov = f.information.inverse();
  if (!cov.allFinite()) {
    throw ProblemError("PCM: the information matrix of factor " + f.from.ToString() + " -> " +
                       f.to.ToString() + " is not invertible");
  }
  return 0.5 * (cov + cov.transpose());
}

using PcmChains = std::unordered_map<Key, PcmChainNode, KeyHash>;

PcmChains BuildPcmChains(const PoseGraph& graph) {
  // Odometry measurement from index k to k+1 per robot (the first one seen).
  std::map<std::pair<uint32_t, uint64_t>, std::pair<Pose3, Matrix6>> step;
  for (const auto& f : graph.factors()) {
    if (!IsOdometry(f)) continue;
    const bool forward = f.to.index == f.from.index + 1;
    const Key& lo = forward ? f.from : f.to;
    const auto id = std::make_pair(lo.robot_id, lo.index);
    if (step.count(id)) continue;
    const Matrix6 cov = PcmCovariance(f);
    if (forward) {
      step[id] = {f.T_from_to, cov};
    } else {  // (z e^n)^-1 = z^-1 e^(-Ad(z) n)
      const Matrix6 ad = se3::Adjoint(f.T_from_to);
      step[id] = {f.T_from_to.Inverse(), ad * cov * ad.transpose()};
    }
  }
  std::map<uint32_t, std::vector<uint64_t>> indices;
  for (const Key& k : graph.keys()) {
    if (k.kind == KeyKind::kPose) indices[k.robot_id].push_back(k.index);
  }
  PcmChains chains;
  int segment = 0;
  for (auto& [robot, idx] : indices) {
    std::sort(idx.begin(), idx.end());
    PcmChainNode node;
    for (size_t n = 0; n < idx.size(); ++n) {
      const auto it =
          n > 0 && idx[n] == idx[n - 1] + 1 ? step.find({robot, idx[n - 1]}) : step.end();
      if (it == step.end()) {
        node = PcmChainNode{++segment, Pose3(), Matrix6::Zero()};
      } else {
        node.P = node.P * it->second.first;
        const Matrix6 ad = se3::Adjoint(node.P);
        node.S += ad * it->second.second * ad.transpose();
      }
      chains[Key::Pose(robot, idx[n])] = node;
    }
  }
  return chains;
}

// One inter-robot loop closure oriented from robot a (lower id) to robot b.
struct PcmCandidate {
  size_t factor = 0;
  Key a, b;
  Pose3 z;
  Matrix6 cov;
};

// Relative pose of l in the frame of k along their chain, with its covariance.
void PcmChainRelative(const PcmChainNode& k, const PcmChainNode& l, Pose3* T, Matrix6* cov) {
  *T = k.P.Inverse() * l.P;
  const Matrix6 ad = se3::Adjoint(l.P.Inverse());
  // Both orders give Ad(P_l^-1) |S_l - S_k| Ad(P_l^-1)^T (see PcmChainNode).
  const Matrix6 dS = (l.S - k.S).trace() >= 0 ? Matrix6(l.S - k.S) : Matrix6(k.S - l.S);
  *cov = ad * dS * ad.transpose();
}

}  // namespace

PcmSummary RunPcm(const PoseGraph& graph, const PcmParams& params) {
  std::string why;
  if (!params.IsValid(&why)) throw ConfigError("pcm", why);
  PcmSummary summary;
  const auto& factors = graph.factors();
  summary.rejected.assign(factors.size(), false);
  const PcmChains chains = BuildPcmChains(graph);

  std::map<std::pair<uint32_t, uint32_t>, std::vector<PcmCandidate>> pairs;
  for (size_t k = 0; k < factors.size(); ++k) {
    const auto& f = factors[k];
    if (!f.IsInterRobot() || f.from.kind != KeyKind::kPose || f.to.kind != KeyKind::kPose) {
      continue;
    }
    if (IsOdometry(f)) continue;
    PcmCandidate c;
    c.factor = k;
    const Matrix6 cov = PcmCovariance(f);
    if (f.from.robot_id < f.to.robot_id) {
      c.a = f.from, c.b = f.to, c.z = f.T_from_to, c.cov = cov;
    } else {
      const Matrix6 ad = se3::Adjoint(f.T_from_to);
      c.a = f.to, c.b = f.from, c.z = f.T_from_to.Inverse(), c.cov = ad * cov * ad.transpose();
    }
    pairs[{c.a.robot_id, c.b.robot_id}].push_back(c);
  }

  for (const auto& [ab, cands] : pairs) {
    PcmPairStats st;
    st.robot_a = ab.first;
    st.robot_b = ab.second;
    st.candidates = cands.size();
    const int m = static_cast<int>(cands.size());
    AdjacencyList adjacency(m);
    for (int p = 0; p < m; ++p) {
      for (int q = p + 1; q < m; ++q) {
        const PcmChainNode& ai = chains.at(cands[p].a);
        const PcmChainNode& ak = chains.at(cands[q].a);
        const PcmChainNode& bj = chains.at(cands[p].b);
        const PcmChainNode& bl = chains.at(cands[q].b);
        bool consistent = true;
        if (ai.segment != ak.segment || bj.segment != bl.segment) {
          ++st.unjudged;  // no odometry path between the endpoints: cannot be tested
        } else {
          Pose3 x_ik, x_lj;
          Matrix6 c_ik, c_lj;
          PcmChainRelative(ai, ak, &x_ik, &c_ik);
          PcmChainRelative(bl, bj, &x_lj, &c_lj);
          const double d2 = PairwiseMahalanobis(cands[p].z, cands[p].cov, cands[q].z, cands[q].cov,
                                                x_ik, c_ik, x_lj, c_lj);
          consistent = d2 <= params.consistency_threshold;
        }
        if (consistent) {
          adjacency[p].push_back(q);
          adjacency[q].push_back(p);
          ++st.consistent;
        }
      }
    }
    std::vector<int> clique;
    if (static_cast<size_t>(m) <= params.exact_max_vertices) {
      const MaxCliqueResult r = MaxClique(adjacency, params.node_budget);
      clique = r.members;
      st.exact = r.exact;
    } else {
      clique = HeuristicMaxClique(adjacency);
      st.exact = false;
    }
    st.kept = clique.size();
    std::vector<bool> in_clique(m, false);
    for (int v : clique) in_clique[v] = true;
    for (int p = 0; p < m; ++p) {
      if (!in_clique[p]) summary.rejected[cands[p].factor] = true;
    }
    // What the protocol exchanges: robot b sends robot a, per distinct endpoint of its
    // loop closures, the segment id (4 bytes), chain pose (12 doubles) and S (21 doubles);
    // robot a answers one byte per loop closure. 16-byte header per message.
    std::vector<Key> ends;
    for (const auto& c : cands) ends.push_back(c.b);
    std::sort(ends.begin(), ends.end());
    ends.erase(std::unique(ends.begin(), ends.end()), ends.end());
    st.messages_sent = 2;
    st.bytes_sent = 16 + ends.size() * (4 + 33 * 8) + 16 + cands.size();
    summary.bytes_sent += st.bytes_sent;
    summary.messages_sent += st.messages_sent;
    summary.pairs.push_back(st);
  }
  return summary;
}

}  // namespace rendezvous::optimizer
