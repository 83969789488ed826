#include "rendezvous/optimizer/dgs_node.h"

#include <algorithm>
#include <stdexcept>

#include "dgs_agent.h"
#include "refine_protocol.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::optimizer {

DgsNode::DgsNode(uint32_t robot, const PoseGraph& local_graph, const std::vector<uint32_t>& team,
                 const Key& anchor, const DgsParams& params, const std::map<Key, Pose3>* warm)
    : robot_(robot), anchor_(anchor), team_(team), order_(params.robot_order), params_(params) {
  std::string why;
  if (!params.IsValid(&why)) throw ConfigError("dgs", why);
  if (order_.empty()) order_ = team_;
  if (std::find(order_.begin(), order_.end(), robot) == order_.end()) {
    throw ConfigError("dgs.robot_order", "robot " + std::to_string(robot) + " is not in the order");
  }
  agent_ = std::make_unique<DgsAgent>(robot, local_graph, anchor, params);
  std::vector<uint32_t> sorted = team_;
  std::sort(sorted.begin(), sorted.end());
  refine_ = std::make_unique<RefineProtocol>(robot, agent_.get(), sorted, params);
  if (agent_->neighbours().empty() && team_.size() > 1) {
    throw ProblemError("robot " + std::to_string(robot) + " has no inter-robot edge");
  }
  if (warm && params.refine) {
    auto pose_of = [&](const Key& k) {
      auto it = warm->find(k);
      if (it == warm->end())
        throw ProblemError("robot " + std::to_string(robot) + ": no warm-start estimate of " +
                           k.ToString());
      return it->second;
    };
    std::vector<Pose3> own;
    for (const Key& k : agent_->own_keys()) own.push_back(pose_of(k));
    const bool gauge = anchor.robot_id == robot;
    pending_ = refine_->StartWarm(std::move(own), gauge, gauge ? pose_of(anchor) : Pose3());
    stage_ = kRefine;
    return;
  }
  StartStage();
}

DgsNode::~DgsNode() = default;

const std::vector<uint32_t>& DgsNode::neighbours() const { return agent_->neighbours(); }

void DgsNode::StartStage() {
  round_ = 0;
  pass_start_round_ = 0;
  pose_pass_ = 0;
  if (stage_ == 0) agent_->StartRotationStage();
  if (stage_ == 1) agent_->StartPoseStage(/*first_pass=*/true);
}

void DgsNode::Receive(const SeparatorMessage& m) {
  const int stage = static_cast<int>(m.stage);
  if (m.stage == DgsStage::kRefine) return refine_->Receive(m);
  if (m.to_robot != robot_ || stage > 1) return;  // not for this robot / not a two-stage round
  if (stage < stage_) return;                     // a stage this robot has finished
  if (stage == stage_ && m.iteration + 1 < round_) return;  // older than any round still needed
  iterates_.emplace(std::make_tuple(stage, m.iteration, m.from_robot), m);  // keeps the first copy
}

void DgsNode::Receive(const DgsStatusMessage& m) {
  const int stage = static_cast<int>(m.stage);
  if (m.stage == DgsStage::kRefine) return refine_->Receive(m);
  if (stage > 1 || stage < stage_) return;
  if (stage == stage_ && m.round + 1 < round_) return;
  statuses_.emplace(std::make_tuple(stage, m.round, m.robot), m);
}

namespace {
size_t Position(const std::vector<uint32_t>& order, uint32_t robot) {
  return static_cast<size_t>(std::find(order.begin(), order.end(), robot) - order.begin());
}
}  // namespace

bool DgsNode::StageFinished() const {
  // All robots' statuses of the last round are in, and they all converged (or the cap).
  if (round_ == pass_start_round_) return false;
  bool all = true;
  for (uint32_t r : team_) {
    auto it = statuses_.find(std::make_tuple(stage_, round_, r));
    if (it == statuses_.end()) return false;
    all = all && it->second.converged;
  }
  return all || static_cast<int>(round_ - pass_start_round_) >= params_.max_iterations;
}

bool DgsNode::ReadyForRound() const {
  const uint32_t next = round_ + 1;
  if (round_ > pass_start_round_) {
    for (uint32_t r : team_) {
      if (!statuses_.count(std::make_tuple(stage_, round_, r))) return false;
    }
  }
  const size_t me = Position(order_, robot_);
  for (uint32_t n : agent_->neighbours()) {
    if (Lost(n)) continue;
    const bool before = params_.order == DgsOrder::kGaussSeidel && Position(order_, n) < me;
    const uint32_t need = before ? next : round_;
    if (need > pass_start_round_ && !iterates_.count(std::make_tuple(stage_, need, n)))
      return false;
  }
  return true;
}

void DgsNode::DoRound(DgsOutbox* out) {
  const uint32_t next = round_ + 1;
  const size_t me = Position(order_, robot_);
  // Deliver exactly what the in-process team would have delivered by now: rounds up to `need`.
  for (uint32_t n : agent_->neighbours()) {
    const bool before = params_.order == DgsOrder::kGaussSeidel && Position(order_, n) < me;
    const uint32_t need = before ? next : round_;
    for (uint32_t i = std::max(need > 1 ? need - 1 : 1, pass_start_round_ + 1); i <= need; ++i) {
      auto it = iterates_.find(std::make_tuple(stage_, i, n));
      if (it != iterates_.end()) agent_->Receive(it->second);
    }
  }
  bool ok = false;
  double change = 0.0;
  if (agent_->CanUpdate()) {
    change = agent_->Update();
    ok = change <= (stage_ == 0 ? params_.rotation_tolerance : params_.pose_tolerance);
  }
  round_ = next;
  rounds_[stage_] = static_cast<int>(round_);
  DgsOutbox mine;
  mine.iterates = agent_->Outgoing(round_, ok);
  DgsStatusMessage st;
  st.robot = robot_;
  st.stage = static_cast<DgsStage>(stage_);
  st.round = round_;
  st.converged = ok;
  st.change = change;
  mine.statuses.push_back(st);
  // Its own status counts like anyone's.
  statuses_.emplace(std::make_tuple(stage_, round_, robot_), st);
  out->iterates.insert(out->iterates.end(), mine.iterates.begin(), mine.iterates.end());
  out->statuses.insert(out->statuses.end(), mine.statuses.begin(), mine.statuses.end());
  auto& recent = last_by_stage_[stage_];
  recent.push_back(std::move(mine));
  if (recent.size() > 2) recent.erase(recent.begin());
}

DgsOutbox DgsNode::Step() {
  DgsOutbox out = std::move(pending_);
  pending_ = DgsOutbox();
  auto append = [&out](const DgsOutbox& box) {
    out.iterates.insert(out.iterates.end(), box.iterates.begin(), box.iterates.end());
    out.statuses.insert(out.statuses.end(), box.statuses.begin(), box.statuses.end());
  };
  while (stage_ != kDone) {
    if (stage_ == kRefine) {
      append(refine_->Step());
      if (refine_->done()) stage_ = kDone;
      break;
    }
    if (StageFinished()) {
      // The stage's last values of every neighbour must be in before projecting/retracting.
      bool have_all = true;
      for (uint32_t n : agent_->neighbours()) {
        have_all = have_all && (Lost(n) || iterates_.count(std::make_tuple(stage_, round_, n)));
      }
      if (!have_all) break;
      for (uint32_t n : agent_->neighbours()) {
        auto it = iterates_.find(std::make_tuple(stage_, round_, n));
        if (it != iterates_.end()) agent_->Receive(it->second);  // a lost one's: its last
      }
      agent_->FinishStage();
      // Forget the finished stage's (or pass's) messages; a faster neighbour's messages of the
      // next pass (later rounds of the same stage) stay.
      const int finished = stage_;
      const uint32_t last = round_;
      auto done_with = [&](int stage, uint32_t round) {
        return stage == finished && round <= last;
      };
      for (auto it = iterates_.begin(); it != iterates_.end();) {
        it = done_with(std::get<0>(it->first), std::get<1>(it->first)) ? iterates_.erase(it)
                                                                       : std::next(it);
      }
      for (auto it = statuses_.begin(); it != statuses_.end();) {
        it = done_with(std::get<0>(it->first), std::get<1>(it->first)) ? statuses_.erase(it)
                                                                       : std::next(it);
      }
      if (stage_ == 1 && pose_pass_ + 1 < params_.pose_passes) {
        // Another Gauss-Newton pass: relinearize where the last one ended; rounds go on.
        ++pose_pass_;
        pass_start_round_ = round_;
        agent_->StartPoseStage(/*first_pass=*/false);
        continue;
      }
      // The refinement's sums need every robot: without a lost one it is skipped.
      const bool refine = params_.refine && lost_.empty();
      stage_ = stage_ == 0 && params_.pose_passes > 0 ? 1 : refine ? kRefine : kDone;
      if (stage_ == 1) StartStage();
      if (stage_ == kRefine) append(refine_->Start());
      continue;
    }
    if (!ReadyForRound()) break;
    DoRound(&out);
  }
  return out;
}

std::string DgsNode::WaitingFor() const {
  if (stage_ == kDone) return "nothing (done)";
  if (stage_ == kRefine) return refine_->WaitingFor();
  std::string out;
  auto add = [&](const std::string& s) { out += (out.empty() ? "" : ", ") + s; };
  const char* stage = stage_ == 0 ? "rotation" : "pose";
  if (round_ > pass_start_round_) {
    for (uint32_t r : team_) {
      if (!statuses_.count(std::make_tuple(stage_, round_, r))) {
        add("status of r" + std::to_string(r) + " (" + stage + " round " + std::to_string(round_) +
            ")");
      }
    }
  }
  const size_t me = Position(order_, robot_);
  const bool finishing = StageFinished();
  for (uint32_t n : agent_->neighbours()) {
    if (Lost(n)) continue;
    const bool before = params_.order == DgsOrder::kGaussSeidel && Position(order_, n) < me;
    const uint32_t need = finishing ? round_ : (before ? round_ + 1 : round_);
    if (need > pass_start_round_ && !iterates_.count(std::make_tuple(stage_, need, n))) {
      add("iterate of r" + std::to_string(n) + " (" + stage + " round " + std::to_string(need) +
          ")");
    }
  }
  return out.empty() ? "nothing" : out;
}

DgsOutbox DgsNode::Republish() const {
  DgsOutbox out;
  for (const auto& [stage, boxes] : last_by_stage_) {
    for (const auto& box : boxes) {
      out.iterates.insert(out.iterates.end(), box.iterates.begin(), box.iterates.end());
      out.statuses.insert(out.statuses.end(), box.statuses.begin(), box.statuses.end());
    }
  }
  if (stage_ == kRefine) {
    const DgsOutbox box = refine_->Republish();
    out.iterates.insert(out.iterates.end(), box.iterates.begin(), box.iterates.end());
    out.statuses.insert(out.statuses.end(), box.statuses.begin(), box.statuses.end());
  }
  return out;
}

void DgsNode::DropRobot(uint32_t lost) {
  if (lost == robot_ || Lost(lost)) return;
  auto it = std::find(team_.begin(), team_.end(), lost);
  if (it == team_.end()) return;
  team_.erase(it);
  lost_.insert(lost);
  if (stage_ == kRefine) {
    refine_->Abandon();
    stage_ = kDone;
  }
}

bool DgsNode::WaitsFor(uint32_t robot) const {
  if (stage_ == kDone || Lost(robot) || robot == robot_) return false;
  if (stage_ == kRefine) return true;  // its exchanges involve the whole team
  if (round_ > pass_start_round_ && !statuses_.count(std::make_tuple(stage_, round_, robot)))
    return true;
  const auto& nb = agent_->neighbours();
  if (std::find(nb.begin(), nb.end(), robot) == nb.end()) return false;
  const bool before =
      params_.order == DgsOrder::kGaussSeidel && Position(order_, robot) < Position(order_, robot_);
  const uint32_t need = StageFinished() ? round_ : (before ? round_ + 1 : round_);
  return need > pass_start_round_ && !iterates_.count(std::make_tuple(stage_, need, robot));
}

int DgsNode::refine_steps() const { return refine_->steps(); }
int DgsNode::refine_inner_iterations() const { return refine_->inner_iterations(); }
int DgsNode::warm_waves() const { return refine_->warm_waves(); }
int DgsNode::refine_exchanges() const { return static_cast<int>(refine_->exchanges()); }
bool DgsNode::refined() const { return refine_->refined(); }

std::vector<std::pair<Key, Pose3>> DgsNode::Estimate() const {
  std::vector<std::pair<Key, Pose3>> out;
  if (anchor_.robot_id == robot_) out.emplace_back(anchor_, Pose3());  // the gauge
  for (size_t v = 0; v < agent_->own_keys().size(); ++v) {
    out.emplace_back(agent_->own_keys()[v], agent_->own_poses()[v]);
  }
  return out;
}

double DgsNode::LocalCost() const { return agent_->LocalCost(); }

}  // namespace rendezvous::optimizer
