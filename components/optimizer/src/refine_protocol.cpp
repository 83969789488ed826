#include "refine_protocol.h"

#include <algorithm>
#include <cmath>

#include "dgs_agent.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::optimizer {

namespace {
// Layout of a kStart exchange's values: positive definite (0/1), b.b, Z^T b (6), the number
// of coarse rows, then per row the robot id and the 36 entries of E_ab (column-major).
constexpr size_t kStartHeader = 9;
constexpr size_t kRowSize = 37;
}  // namespace

RefineProtocol::RefineProtocol(uint32_t robot, DgsAgent* agent, std::vector<uint32_t> team,
                               const DgsParams& params)
    : robot_(robot), agent_(agent), team_(std::move(team)), params_(params) {
  for (size_t i = 0; i < team_.size(); ++i) position_[team_[i]] = i;
}

bool RefineProtocol::NeedsSums(Phase p) const {
  return p != Phase::kFinal && p != Phase::kIdle && p != Phase::kDone;
}

bool RefineProtocol::NeedsSeparators(Phase p) const {
  return p == Phase::kDirection || p == Phase::kFinal || p == Phase::kWarm;
}

void RefineProtocol::Receive(const SeparatorMessage& m) {
  if (m.stage != DgsStage::kRefine || m.to_robot != robot_) return;
  const auto& n = agent_->neighbours();
  if (std::find(n.begin(), n.end(), m.from_robot) == n.end()) {
    throw ProblemError("refinement iterate from robot " + std::to_string(m.from_robot) +
                       ", which is not a neighbour of robot " + std::to_string(robot_));
  }
  if (m.values.size() != 6 * m.indices.size() && m.values.size() != 12 * m.indices.size()) {
    throw ProblemError("refinement iterate from robot " + std::to_string(m.from_robot) + ": " +
                       std::to_string(m.values.size()) + " values for " +
                       std::to_string(m.indices.size()) + " poses");
  }
  if (m.iteration < seq_ || m.iteration > seq_ + 2)
    return;  // consumed already / cannot be meant yet
  separators_.emplace(std::make_pair(m.iteration, m.from_robot), m);
}

void RefineProtocol::Receive(const DgsStatusMessage& m) {
  if (m.stage != DgsStage::kRefine) return;
  if (!position_.count(m.robot)) {
    throw ProblemError("refinement sums from robot " + std::to_string(m.robot) +
                       ", which is not in the team");
  }
  if (m.round < seq_ || m.round > seq_ + 2) return;
  sums_.emplace(std::make_pair(m.round, m.robot), m);
}

bool RefineProtocol::Complete() const {
  if (NeedsSums(phase_)) {
    for (uint32_t r : team_) {
      if (!sums_.count({seq_, r})) return false;
    }
  }
  if (NeedsSeparators(phase_)) {
    for (uint32_t n : agent_->neighbours()) {
      if (!separators_.count({seq_, n})) return false;
    }
  }
  return true;
}

double RefineProtocol::Sum(size_t index) const {
  // In the team's ascending order, from zero: the in-process team's order of summation.
  double s = 0.0;
  for (uint32_t r : team_) {
    const auto& v = sums_.at({seq_, r}).values;
    if (index >= v.size()) {
      throw ProblemError("refinement exchange " + std::to_string(seq_) + ": robot " +
                         std::to_string(r) + " sent " + std::to_string(v.size()) +
                         " values, expected more than " + std::to_string(index));
    }
    s += v[index];
  }
  return s;
}

void RefineProtocol::Post(Phase next, std::vector<double> sums, bool separators, DgsOutbox* out) {
  // Everything of the exchange just completed has been used.
  for (auto it = sums_.begin(); it != sums_.end();)
    it = it->first.first <= seq_ ? sums_.erase(it) : std::next(it);
  for (auto it = separators_.begin(); it != separators_.end();) {
    it = it->first.first <= seq_ ? separators_.erase(it) : std::next(it);
  }
  ++seq_;
  phase_ = next;
  DgsOutbox box;
  if (NeedsSums(next)) {
    DgsStatusMessage st;
    st.robot = robot_;
    st.stage = DgsStage::kRefine;
    st.round = seq_;
    st.values = std::move(sums);
    sums_.emplace(std::make_pair(seq_, robot_), st);
    box.statuses.push_back(std::move(st));
  }
  if (separators) {
    box.iterates = next == Phase::kDirection ? agent_->OutgoingPreconditioned(seq_)
                   : next == Phase::kWarm    ? agent_->OutgoingPoses(seq_, initialized_)
                                             : agent_->Outgoing(seq_, false);
  }
  out->iterates.insert(out->iterates.end(), box.iterates.begin(), box.iterates.end());
  out->statuses.insert(out->statuses.end(), box.statuses.begin(), box.statuses.end());
  recent_.push_back(std::move(box));
  if (recent_.size() > 2) recent_.erase(recent_.begin());
}

DgsOutbox RefineProtocol::Start() {
  DgsOutbox out;
  Post(Phase::kCost0, {agent_->LocalCost()}, false, &out);
  return out;
}

DgsOutbox RefineProtocol::StartWarm(std::vector<Pose3> own_poses, bool holds_gauge,
                                    const Pose3& gauge_pose) {
  agent_->SetOwnPoses(std::move(own_poses));
  if (holds_gauge) agent_->Regauge(gauge_pose);
  initialized_ = holds_gauge;
  DgsOutbox out;
  Post(Phase::kWarm, {initialized_ ? 1.0 : 0.0}, true, &out);
  return out;
}

void RefineProtocol::BeginAttempt(DgsOutbox* out) {
  // One outer step (dgs.cpp, RunDistributedGaussSeidel): Newton's model where it is positive
  // definite, else Gauss-Newton; conjugate gradients start at x = 0, r = b.
  std::vector<double> v(kStartHeader, 0.0);
  if (agent_->StartRefineStep(newton_)) {
    v[0] = 1.0;
    v[1] = agent_->PcgStart();
    const Vector6 cr = agent_->CoarseResidual();
    std::copy(cr.data(), cr.data() + 6, v.begin() + 2);
    const auto rows = agent_->CoarseRows();
    v[kStartHeader - 1] = static_cast<double>(rows.size());
    for (const auto& [robot, block] : rows) {
      v.push_back(static_cast<double>(robot));
      v.insert(v.end(), block.data(), block.data() + 36);
    }
  }
  Post(Phase::kStart, std::move(v), false, out);
}

void RefineProtocol::Precondition(DgsOutbox* out) {
  // Two-level additive Schwarz (DgsAgent::PcgStart): the coarse solve is the same at every
  // robot, since every robot has the same E and Z^T r. rc is read from this exchange's sums.
  const int n = static_cast<int>(team_.size());
  const size_t offset = phase_ == Phase::kStart ? 2 : 1;  // where Z^T r sits in the values
  Eigen::VectorXd rc(6 * n);
  for (int i = 0; i < n; ++i) {
    const auto& v = sums_.at({seq_, team_[i]}).values;
    if (v.size() < offset + 6)
      throw ProblemError("refinement exchange " + std::to_string(seq_) + ": too few values");
    for (int k = 0; k < 6; ++k) rc(6 * i + k) = v[offset + k];
  }
  const Eigen::VectorXd c = coarse_.solve(rc);
  const double rz = agent_->Precondition(c.segment<6>(6 * static_cast<int>(position_.at(robot_))));
  Post(Phase::kDirection, {rz}, true, out);
}

void RefineProtocol::Finish(bool refined) {
  refined_ = refined;
  phase_ = Phase::kDone;
}

void RefineProtocol::Abandon() {
  if (phase_ == Phase::kDone) return;
  // After kFinal the own poses hold the step (FinishStage); its team cost is summed in kCost.
  if (phase_ == Phase::kCost) agent_->RevertStep();
  Finish(false);
}

void RefineProtocol::Advance(DgsOutbox* out) {
  switch (phase_) {
    case Phase::kWarm: {
      ++waves_;
      std::vector<SeparatorMessage> ready;
      for (uint32_t n : agent_->neighbours()) {
        const SeparatorMessage& m = separators_.at({seq_, n});
        if (m.initialized) ready.push_back(m);
      }
      if (Sum(0) ==
          static_cast<double>(team_.size())) {  // everyone has an estimate in the gauge's frame
        for (const auto& m : ready) agent_->ReceivePoses(m);
        Post(Phase::kCost0, {agent_->LocalCost()}, false, out);
        return;
      }
      if (waves_ > static_cast<int>(team_.size())) {
        throw ProblemError("warm start: after " + std::to_string(waves_) +
                           " waves some robots still have no " +
                           "estimate in the team's frame (robot " + std::to_string(robot_) +
                           (initialized_ ? " has one)" : " has none)"));
      }
      if (!initialized_ && !ready.empty()) initialized_ = agent_->AlignTo(ready);
      Post(Phase::kWarm, {initialized_ ? 1.0 : 0.0}, true, out);
      return;
    }
    case Phase::kCost0:
      cost_ = Sum(0);
      step_ = 1;
      newton_ = true;
      if (params_.max_refine_steps < 1) return Finish(false);
      return BeginAttempt(out);
    case Phase::kStart: {
      bool pd = true;
      for (uint32_t r : team_) pd = pd && sums_.at({seq_, r}).values.at(0) != 0.0;
      if (!pd) {
        if (!newton_) return Finish(false);
        newton_ = false;
        return BeginAttempt(out);
      }
      // Team::Pcg: the inexact-Newton target (Eisenstat & Walker 1996), the coarse matrix.
      const double bb = Sum(1);
      if (g0_ <= 0) g0_ = std::sqrt(bb);
      tol_ = std::max(params_.refine_inner_tolerance,
                      std::min(0.1, std::sqrt(bb) / std::max(g0_, 1e-300)));
      target_ = tol_ * std::sqrt(bb);
      const int n = static_cast<int>(team_.size());
      Eigen::MatrixXd e = Eigen::MatrixXd::Zero(6 * n, 6 * n);
      for (int i = 0; i < n; ++i) {
        const auto& v = sums_.at({seq_, team_[i]}).values;
        const size_t rows = v.size() >= kStartHeader ? static_cast<size_t>(v[kStartHeader - 1]) : 0;
        if (v.size() != kStartHeader + kRowSize * rows) {
          throw ProblemError("refinement start from robot " + std::to_string(team_[i]) + ": " +
                             std::to_string(v.size()) + " values do not hold " +
                             std::to_string(rows) + " coarse rows");
        }
        for (size_t k = 0; k < rows; ++k) {
          const double* row = &v[kStartHeader + kRowSize * k];
          const auto it = position_.find(static_cast<uint32_t>(row[0]));
          if (row[0] < 0 || it == position_.end()) {
            throw ProblemError("refinement start from robot " + std::to_string(team_[i]) +
                               ": coarse row of unknown robot " + std::to_string(row[0]));
          }
          e.block<6, 6>(6 * i, 6 * static_cast<int>(it->second)) =
              Eigen::Map<const Matrix6>(row + 1);
        }
      }
      coarse_.compute(0.5 * (e + e.transpose()));
      iteration_ = 0;
      return Precondition(out);
    }
    case Phase::kDirection: {
      const double rz = Sum(0);
      beta_ = iteration_ == 0 ? 0.0 : rz / rz_;
      rz_ = rz;
      agent_->PcgDirection(beta_);
      for (uint32_t n : agent_->neighbours()) {
        SeparatorMessage p = separators_.at({seq_, n});  // z at n's separators
        auto last = direction_.find(n);
        if (iteration_ > 0 && last != direction_.end()) {
          if (last->second.indices != p.indices) {
            throw ProblemError("refinement iterate from robot " + std::to_string(n) +
                               ": its separators changed");
          }
          for (size_t k = 0; k < p.values.size(); ++k)
            p.values[k] = p.values[k] + beta_ * last->second.values[k];
        }
        agent_->Receive(p);
        direction_[n] = std::move(p);
      }
      ++iteration_;
      Post(Phase::kApply, {agent_->PcgApply()}, false, out);
      return;
    }
    case Phase::kApply: {
      const double pq = Sum(0);
      if (!(pq > 0)) {  // not positive definite after all
        inner_ += iteration_ - 1;
        if (!newton_) return Finish(false);
        newton_ = false;
        return BeginAttempt(out);
      }
      const double rr = agent_->PcgStep(rz_ / pq);
      const Vector6 cr = agent_->CoarseResidual();
      std::vector<double> v = {rr};
      v.insert(v.end(), cr.data(), cr.data() + 6);
      Post(Phase::kResidual, std::move(v), false, out);
      return;
    }
    case Phase::kResidual:
      if (std::sqrt(Sum(0)) <= target_ || iteration_ >= params_.max_inner_iterations) {
        inner_ += iteration_;
        agent_->PcgFinish();
        Post(Phase::kFinal, {}, true, out);
        return;
      }
      return Precondition(out);
    case Phase::kFinal:
      for (uint32_t n : agent_->neighbours()) agent_->Receive(separators_.at({seq_, n}));
      agent_->FinishStage();
      Post(Phase::kCost, {agent_->LocalCost()}, false, out);
      return;
    case Phase::kCost: {
      const double cost = Sum(0);
      if (cost > cost_ * (1 + 1e-12) && newton_) {  // Newton made it worse: Gauss-Newton instead
        agent_->RevertStep();
        newton_ = false;
        return BeginAttempt(out);
      }
      steps_ = step_;
      const double rel = (cost_ - cost) / std::max(cost_, 1e-300);
      cost_ = std::min(cost_, cost);
      if (std::abs(rel) <= params_.refine_relative_tolerance) return Finish(true);
      if (step_ >= params_.max_refine_steps) return Finish(false);
      ++step_;
      newton_ = true;
      return BeginAttempt(out);
    }
    case Phase::kIdle:
    case Phase::kDone:
      return;
  }
}

DgsOutbox RefineProtocol::Step() {
  DgsOutbox out;
  while (phase_ != Phase::kIdle && phase_ != Phase::kDone && Complete()) Advance(&out);
  return out;
}

DgsOutbox RefineProtocol::Republish() const {
  DgsOutbox out;
  for (const auto& box : recent_) {
    out.iterates.insert(out.iterates.end(), box.iterates.begin(), box.iterates.end());
    out.statuses.insert(out.statuses.end(), box.statuses.begin(), box.statuses.end());
  }
  return out;
}

std::string RefineProtocol::WaitingFor() const {
  std::string out;
  auto add = [&](const std::string& s) { out += (out.empty() ? "" : ", ") + s; };
  const std::string at = " (refinement exchange " + std::to_string(seq_) + ")";
  if (NeedsSums(phase_)) {
    for (uint32_t r : team_) {
      if (!sums_.count({seq_, r})) add("sums of r" + std::to_string(r) + at);
    }
  }
  if (NeedsSeparators(phase_)) {
    for (uint32_t n : agent_->neighbours()) {
      if (!separators_.count({seq_, n})) add("iterate of r" + std::to_string(n) + at);
    }
  }
  return out.empty() ? "nothing" : out;
}

}  // namespace rendezvous::optimizer
