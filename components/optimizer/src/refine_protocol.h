// The refinement stage of Distributed Gauss-Seidel (RunDistributedGaussSeidel with
// DgsParams::refine, dgs.cpp) as one robot's message-driven state machine, so that a team runs
// it over DDS. The robots go through numbered exchanges in lockstep. An exchange carries either
// this robot's terms of team-wide sums (a DgsStatusMessage of stage kRefine with `values`, sent
// to the whole team), or its separator values (SeparatorMessages of stage kRefine, to its
// neighbours), or both. Every robot adds the terms in the team's ascending id order, so all of
// them take the same decisions (step accepted, reverted, done) and the result equals the
// in-process refinement.
//
// Warm start (StartWarm): instead of the two stages, the team starts from the robots' current
// estimates, each in its own frame. The robot that holds the gauge is initialised; in waves of
// exchanges every robot sends its separators' poses (or that it has none yet), and a robot
// with an initialised neighbour moves its estimate rigidly onto what the joining factors
// predict (DgsAgent::AlignTo), as flagged initialisation does (Choudhary et al. IJRR 2017,
// Sec. 4.3), at the level of whole sub-maps. Once all are initialised, the refinement starts.
//
// One conjugate-gradient iteration costs three exchanges: p.Hp, then r.r with the coarse
// residual Z^T r, then r.z with z at the separators (each neighbour forms p = z + beta p
// itself, which saves the fourth exchange of the textbook method).
#pragma once

#include <Eigen/Cholesky>
#include <map>
#include <string>
#include <vector>

#include "rendezvous/optimizer/dgs_node.h"

namespace rendezvous::optimizer {

class DgsAgent;

class RefineProtocol {
 public:
  /// `team` ascending; `agent` is the robot's agent, at the end of the two stages when Start()
  /// is called.
  RefineProtocol(uint32_t robot, DgsAgent* agent, std::vector<uint32_t> team,
                 const DgsParams& params);

  /// Messages of stage kRefine (earlier ones are kept until Start). Throws ProblemError for a
  /// malformed one (wrong number of values, unknown robot).
  void Receive(const SeparatorMessage& message);
  void Receive(const DgsStatusMessage& message);

  /// Begins with the two-stage estimate; returns what to send.
  DgsOutbox Start();
  /// Begins with `own_poses` (own_keys() order, any frame); `holds_gauge`: this robot's
  /// factors reference the gauge pose at `gauge_pose` in the same frame.
  DgsOutbox StartWarm(std::vector<Pose3> own_poses, bool holds_gauge, const Pose3& gauge_pose);
  /// Warm start: the waves it took (0 after a cold start).
  int warm_waves() const { return waves_; }
  /// Does every exchange it can; returns what to send.
  DgsOutbox Step();
  /// Ends the refinement at the last accepted step (a robot of the team is lost): a step whose
  /// team cost was not yet known is reverted. refined() is false afterwards.
  void Abandon();
  /// The last two exchanges' messages again (for lossy links).
  DgsOutbox Republish() const;

  bool done() const { return phase_ == Phase::kDone; }
  /// Refined to DgsParams::refine_relative_tolerance (false: stopped at a cap or a failure).
  bool refined() const { return refined_; }
  int steps() const { return steps_; }
  int inner_iterations() const { return inner_; }
  uint32_t exchanges() const { return seq_; }
  /// The team's cost after the last accepted step (the two-stage cost before any).
  double cost() const { return cost_; }
  std::string WaitingFor() const;

 private:
  // What the current exchange (seq_) collects.
  enum class Phase {
    kIdle,
    kWarm,       // warm start: initialised or not, and the separators' poses
    kCost0,      // the two-stage cost
    kStart,      // positive definiteness, b.b, Z^T b and the coarse rows
    kDirection,  // r.z, and z at the separators
    kApply,      // p.Hp
    kResidual,   // r.r and Z^T r
    kFinal,      // the solution x at the separators
    kCost,       // the cost after the step
    kDone,
  };
  bool NeedsSums(Phase p) const;
  bool NeedsSeparators(Phase p) const;
  bool Complete() const;
  double Sum(size_t index) const;
  void Post(Phase next, std::vector<double> sums, bool separators, DgsOutbox* out);
  void BeginAttempt(DgsOutbox* out);
  void Precondition(DgsOutbox* out);
  void Advance(DgsOutbox* out);
  void Finish(bool refined);

  uint32_t robot_;
  DgsAgent* agent_;
  std::vector<uint32_t> team_;
  std::map<uint32_t, size_t> position_;
  DgsParams params_;
  Phase phase_ = Phase::kIdle;
  uint32_t seq_ = 0;
  std::map<std::pair<uint32_t, uint32_t>, DgsStatusMessage> sums_;        // (seq, robot)
  std::map<std::pair<uint32_t, uint32_t>, SeparatorMessage> separators_;  // (seq, neighbour)
  std::map<uint32_t, SeparatorMessage> direction_;  // each neighbour's p at its separators
  std::vector<DgsOutbox> recent_;

  // The outer iteration (dgs.cpp, RunDistributedGaussSeidel) and the conjugate gradients
  // (Team::Pcg) as state.
  double cost_ = 0, g0_ = 0, tol_ = 0, target_ = 0, rz_ = 0, beta_ = 0;
  bool newton_ = true, refined_ = false, initialized_ = false;
  int waves_ = 0;
  int step_ = 0, iteration_ = 0, steps_ = 0, inner_ = 0;
  Eigen::LDLT<Eigen::MatrixXd> coarse_;
};

}  // namespace rendezvous::optimizer
