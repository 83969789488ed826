// One robot of the Distributed Gauss-Seidel method: its local factors, its block of the
// team's linear system, and the separator values it has received. No transport: the driver
// (in process, or the DDS component) moves SeparatorMessages between agents.
#pragma once

#include <Eigen/Core>
#include <map>
#include <memory>
#include <vector>

#include "block_matrix.h"
#include "rendezvous/optimizer/dgs.h"

namespace rendezvous::optimizer {

class DgsAgent {
 public:
  /// Takes from `team` only what robot `robot` has locally: its poses and every factor that
  /// touches one of them. `anchor` is the gauge pose (held at the identity).
  DgsAgent(uint32_t robot, const PoseGraph& team, const Key& anchor, const DgsParams& params);

  uint32_t robot() const { return robot_; }
  const std::vector<uint32_t>& neighbours() const { return neighbours_; }
  size_t NumPoses() const { return own_keys_.size(); }
  size_t NumSeparators() const;

  /// Rotation stage (Choudhary et al. IJRR 2017 Eq. 9: the chordal relaxation, rows of each
  /// rotation as unknowns); all estimates start at zero, nobody is initialised but the anchor.
  void StartRotationStage();
  /// Pose stage: one Gauss-Newton step of the full objective (IJRR 2017 Eq. 10-11) linearised
  /// at the projected rotations with zero translations.
  /// Linearizes at the current estimate. `first_pass`: flagged initialisation starts over
  /// (later Gauss-Newton passes start from estimates every robot already has).
  void StartPoseStage(bool first_pass = true);
  /// Refinement step: the same linear system at the current estimate; with `newton` the exact
  /// second-order term of the chordal objective is added. False if the local block is not
  /// positive definite.
  bool StartRefineStep(bool newton);

  void Receive(const SeparatorMessage& message);
  /// Flagged initialisation: true once some coupling is usable (anchor or an initialised
  /// neighbour); without flags always true.
  bool CanUpdate() const;
  /// One block update y_a <- (1 - gamma) y_a + gamma H_aa^-1 (g_a - sum_b H_ab y_b)
  /// (IJRR 2017 Eq. 14 for Jacobi, Eq. 15 for Gauss-Seidel, the order set by the driver).
  /// Returns |y_new - y_old|.
  double Update();
  double SolutionNorm() const { return y_.norm(); }
  bool initialized() const { return initialized_; }

  /// Messages with this robot's current separator values, one per neighbour.
  std::vector<SeparatorMessage> Outgoing(uint32_t iteration, bool converged) const;
  /// The same messages with the preconditioned residual z (see Precondition) instead: a
  /// neighbour that holds the last direction p forms the next, z + beta p, itself.
  std::vector<SeparatorMessage> OutgoingPreconditioned(uint32_t iteration) const;

  /// Ends the stage: projects rotations (rotation stage) or retracts the own and neighbour
  /// linearisation points by the last solution and last received values (pose, refinement).
  void FinishStage();
  /// Distributed preconditioned conjugate gradients on the refinement system. The
  /// preconditioner is two-level additive Schwarz (Toselli & Widlund, Domain Decomposition
  /// Methods, 2005, Sec. 2.3 and 3.10): this robot's own exact block H_aa^-1 plus a coarse
  /// correction Z E^-1 Z^T over the rigid motions Z of each robot's sub-map (E = Z^T H Z, 6 per
  /// robot). The coarse space removes the slow inter-robot modes that block iterations alone
  /// resolve only in thousands of rounds (parking-garage).
  /// x = 0, r = b; returns b.b of the own rows.
  double PcgStart();
  /// The own blocks E_ab = Z_a^T H_ab Z_b of the coarse matrix, keyed by robot b (incl. a).
  std::map<uint32_t, Matrix6> CoarseRows() const;
  /// Z_a^T r_a.
  Vector6 CoarseResidual() const;
  /// z = H_aa^-1 r + Z_a c_a; returns r.z of the own rows.
  double Precondition(const Vector6& c_a);
  /// p = z + beta p (the value Outgoing carries).
  void PcgDirection(double beta);
  /// q = H p for the own rows (uses the neighbours' p); returns p.q of the own rows.
  double PcgApply();
  /// x += alpha p, r -= alpha q; returns r.r of the own rows.
  double PcgStep(double alpha);
  /// Makes x the value that Outgoing carries (before the final exchange).
  void PcgFinish() { y_ = x_; }

  /// Warm start (RefineProtocol): the own poses, in own_keys() order, in any frame.
  void SetOwnPoses(std::vector<Pose3> poses);
  /// Moves the own poses by one transform so that a pose at `anchor_pose` (the gauge, which
  /// this robot's factors reference) becomes the identity.
  void Regauge(const Pose3& anchor_pose);
  /// Messages with the full poses of the separators (R column-major, then t: 12 values each);
  /// with `initialized` false, messages without poses (this robot has no estimate yet).
  std::vector<SeparatorMessage> OutgoingPoses(uint32_t iteration, bool initialized) const;
  /// Takes the neighbour poses such a message carries as their linearisation points.
  void ReceivePoses(const SeparatorMessage& message);
  /// Moves the own poses rigidly onto the neighbour poses of `messages` through the factors
  /// that join them: a least-squares fit of the positions the factors predict (Umeyama, IEEE
  /// PAMI 1991, Eq. 40-42) when they span a plane, else the chordal mean of the predicted
  /// rotations and the mean offset. False when no factor joins an own pose to those poses.
  bool AlignTo(const std::vector<SeparatorMessage>& messages);

  /// Restores the estimate from before the last FinishStage of a refinement step.
  void RevertStep();

  /// This robot's share of the SE-Sync objective: factors whose `from` pose is its own.
  double LocalCost() const;
  /// Own poses with their keys.
  const std::vector<Key>& own_keys() const { return own_keys_; }
  const std::vector<Pose3>& own_poses() const { return own_poses_; }

 private:
  struct Slot {  // a pose of another robot (or the anchor) referenced by a local factor
    Key key;
    bool fixed = false;  // the anchor
    Pose3 linpoint;      // its estimate as this robot knows it
    Pose3 saved;
    Eigen::MatrixXd value;  // its current solution block (bs x k)
  };
  struct Endpoint {
    bool own;
    int index;  // own block or slot
  };
  struct Coupling {  // a factor between an own pose and a slot
    int own;
    int slot;
    Eigen::MatrixXd h_os;  // H(own, slot), bs x bs
    Eigen::MatrixXd h_oo;  // contribution to H(own, own)
    Eigen::MatrixXd g_o;   // contribution to the right side, bs x k
  };

  std::vector<SeparatorMessage> OutgoingOf(const Eigen::MatrixXd& values, uint32_t iteration,
                                           bool converged) const;
  void BuildSystem(int block_size, int columns);
  void Linearize(bool newton);
  bool SlotActive(int slot) const;
  bool Refactor();
  Pose3 PoseOf(const Endpoint& e) const;
  static Matrix6 RigidMotionBasis(const Pose3& pose);

  uint32_t robot_;
  DgsParams params_;
  DgsStage stage_ = DgsStage::kRotation;
  std::vector<Key> own_keys_;
  std::map<Key, int> own_index_;
  std::vector<Pose3> own_poses_, saved_own_;
  std::vector<Slot> slots_;
  std::map<Key, int> slot_index_;
  std::vector<RelativePoseFactor> factors_;
  std::vector<std::pair<Endpoint, Endpoint>> ends_;
  std::vector<uint32_t> neighbours_;
  std::map<uint32_t, std::vector<int>> send_lists_;  // neighbour -> own blocks it references
  std::map<uint32_t, bool> neighbour_initialized_;

  int bs_ = 3, k_ = 3;
  std::vector<std::pair<int, int>> pairs_;  // own-own couplings (the pattern of H_aa)
  std::unique_ptr<BlockSymmetricMatrix> h_;
  std::vector<double> h_base_;  // values of the own-factor part of H
  Eigen::MatrixXd g_base_;
  std::vector<Coupling> couplings_;
  std::vector<bool> active_;  // per coupling, as in the last factorisation
  SparseCholesky cholesky_;
  bool factorized_ = false;
  bool initialized_ = false;
  Eigen::MatrixXd y_;
  Eigen::MatrixXd x_, r_, z_, q_;  // conjugate-gradient state (p lives in y_)
  Eigen::MatrixXd z_basis_;        // rigid motions of the own poses, 6 n_a x 6
};

}  // namespace rendezvous::optimizer
