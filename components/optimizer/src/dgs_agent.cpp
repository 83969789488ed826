#include "dgs_agent.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <set>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/se3.h"
#include "rendezvous/optimizer/linearization.h"

namespace rendezvous::optimizer {

using Eigen::Matrix3d;
using Eigen::MatrixXd;

DgsAgent::DgsAgent(uint32_t robot, const PoseGraph& team, const Key& anchor,
                   const DgsParams& params)
    : robot_(robot), params_(params) {
  for (const Key& key : team.keys()) {
    if (key.robot_id == robot && key != anchor) {
      own_index_[key] = static_cast<int>(own_keys_.size());
      own_keys_.push_back(key);
    }
  }
  own_poses_.assign(own_keys_.size(), Pose3());
  std::set<uint32_t> nbrs;
  auto endpoint = [&](const Key& key) -> Endpoint {
    if (auto it = own_index_.find(key); it != own_index_.end()) return {true, it->second};
    auto it = slot_index_.find(key);
    if (it == slot_index_.end()) {
      Slot s;
      s.key = key;
      s.fixed = (key == anchor);
      it = slot_index_.emplace(key, static_cast<int>(slots_.size())).first;
      slots_.push_back(s);
      if (!s.fixed) nbrs.insert(key.robot_id);
    }
    return {false, it->second};
  };
  for (const auto& f : team.factors()) {
    const bool mine = (f.from.robot_id == robot && f.from != anchor) ||
                      (f.to.robot_id == robot && f.to != anchor);
    if (!mine) continue;
    factors_.push_back(f);
    ends_.emplace_back(endpoint(f.from), endpoint(f.to));
  }
  neighbours_.assign(nbrs.begin(), nbrs.end());
  for (uint32_t n : neighbours_) neighbour_initialized_[n] = false;
  // Which own poses each neighbour references: those are the separators sent to it.
  std::map<uint32_t, std::set<int>> lists;
  for (const auto& [a, b] : ends_) {
    if (a.own && !b.own && !slots_[b.index].fixed)
      lists[slots_[b.index].key.robot_id].insert(a.index);
    if (b.own && !a.own && !slots_[a.index].fixed)
      lists[slots_[a.index].key.robot_id].insert(b.index);
  }
  for (auto& [n, l] : lists) send_lists_[n].assign(l.begin(), l.end());
  // The block system's pattern: own-own couplings.
  std::vector<std::pair<int, int>> pairs;
  for (const auto& [a, b] : ends_) {
    if (a.own && b.own) pairs.emplace_back(a.index, b.index);
  }
  pairs_ = std::move(pairs);
}

size_t DgsAgent::NumSeparators() const {
  std::set<int> all;
  for (const auto& [n, l] : send_lists_) all.insert(l.begin(), l.end());
  return all.size();
}

bool DgsAgent::SlotActive(int slot) const {
  if (slots_[slot].fixed || !params_.flagged_init) return true;
  return neighbour_initialized_.at(slots_[slot].key.robot_id);
}

Pose3 DgsAgent::PoseOf(const Endpoint& e) const {
  return e.own ? own_poses_[e.index] : slots_[e.index].linpoint;
}

void DgsAgent::BuildSystem(int block_size, int columns) {
  bs_ = block_size;
  k_ = columns;
  const int n = static_cast<int>(own_keys_.size());
  if (!h_ || h_->block_size() != bs_) {
    h_ = std::make_unique<BlockSymmetricMatrix>(n, bs_, pairs_);
    if (n > 0) cholesky_.Analyze(h_->csc());
  }
  h_->SetZero();
  g_base_ = MatrixXd::Zero(n * bs_, k_);
  couplings_.clear();
  y_ = MatrixXd::Zero(n * bs_, k_);
  for (auto& s : slots_) s.value = MatrixXd::Zero(bs_, k_);
  factorized_ = false;
}

void DgsAgent::StartRotationStage() {
  stage_ = DgsStage::kRotation;
  BuildSystem(3, 3);
  initialized_ = false;
  for (auto& [n, init] : neighbour_initialized_) init = !params_.flagged_init;
  // Row r of R_j - R_i R_ij = 0 reads x_j - R_ij^T x_i = 0 with x = R[r,:]^T: one 3x3-block
  // system with three right sides (the same relaxation as ChordalInitialization).
  for (size_t k = 0; k < factors_.size(); ++k) {
    const auto& f = factors_[k];
    const auto& [a, b] = ends_[k];
    const double w = f.kappa;
    const Matrix3d Hab = -w * f.T_from_to.R;  // block (from, to); A_from = -R_ij^T, A_to = I
    const Matrix3d wI = w * Matrix3d::Identity();
    if (a.own && b.own) {
      h_->AddDiagonal(a.index, wI);
      h_->AddDiagonal(b.index, wI);
      h_->AddOffDiagonal(a.index, b.index, Hab);
    } else {
      const bool from_own = a.own;
      Coupling c;
      c.own = from_own ? a.index : b.index;
      c.slot = from_own ? b.index : a.index;
      c.h_os = from_own ? MatrixXd(Hab) : MatrixXd(Hab.transpose());
      c.h_oo = wI;
      c.g_o = MatrixXd::Zero(3, 3);
      couplings_.push_back(c);
    }
  }
  for (auto& s : slots_) {
    if (s.fixed) s.value = s.linpoint.R.transpose();  // the anchor's rows
  }
  h_base_ = h_->csc().values;
}

void DgsAgent::Linearize(bool newton) {
  BuildSystem(6, 1);
  FactorLinearization<12> lin;
  std::vector<Matrix3d> E(own_keys_.size(), Matrix3d::Zero());
  for (size_t k = 0; k < factors_.size(); ++k) {
    const auto& f = factors_[k];
    const auto& [a, b] = ends_[k];
    const Pose3 pa = PoseOf(a), pb = PoseOf(b);
    LinearizeChordal(f, pa, pb, &lin);
    if (newton) {
      Matrix3d Ea = Matrix3d::Zero(), Eb = Matrix3d::Zero();
      AccumulateChordalRotationGradient(f, pa, pb, &Ea, &Eb);
      if (a.own) E[a.index] += Ea;
      if (b.own) E[b.index] += Eb;
    }
    if (a.own && b.own) {
      h_->AddDiagonal(a.index, (lin.J_i.transpose() * lin.J_i).eval());
      h_->AddDiagonal(b.index, (lin.J_j.transpose() * lin.J_j).eval());
      h_->AddOffDiagonal(a.index, b.index, (lin.J_i.transpose() * lin.J_j).eval());
      g_base_.middleRows<6>(6 * a.index) -= lin.J_i.transpose() * lin.r;
      g_base_.middleRows<6>(6 * b.index) -= lin.J_j.transpose() * lin.r;
    } else {
      const bool from_own = a.own;
      const auto& Jo = from_own ? lin.J_i : lin.J_j;
      const auto& Js = from_own ? lin.J_j : lin.J_i;
      Coupling c;
      c.own = from_own ? a.index : b.index;
      c.slot = from_own ? b.index : a.index;
      c.h_os = Jo.transpose() * Js;
      c.h_oo = Jo.transpose() * Jo;
      c.g_o = -(Jo.transpose() * lin.r);
      couplings_.push_back(c);
    }
  }
  if (newton) {
    Matrix6 block = Matrix6::Zero();
    for (size_t v = 0; v < own_keys_.size(); ++v) {
      block.bottomRightCorner<3, 3>() = ChordalCurvature(own_poses_[v].R, E[v]);
      h_->AddDiagonal(static_cast<int>(v), block);
    }
  }
  h_base_ = h_->csc().values;
}

void DgsAgent::StartPoseStage(bool first_pass) {
  stage_ = DgsStage::kPose;
  initialized_ = !first_pass;
  for (auto& [n, init] : neighbour_initialized_) init = !first_pass || !params_.flagged_init;
  Linearize(false);
}

bool DgsAgent::StartRefineStep(bool newton) {
  stage_ = DgsStage::kRefine;
  initialized_ = true;
  for (auto& [n, init] : neighbour_initialized_) init = true;
  Linearize(newton);
  return Refactor();
}

bool DgsAgent::Refactor() {
  std::vector<double>& values = h_->mutable_values();
  values = h_base_;
  active_.assign(couplings_.size(), false);
  for (size_t c = 0; c < couplings_.size(); ++c) {
    active_[c] = SlotActive(couplings_[c].slot);
    if (active_[c]) h_->AddDiagonal(couplings_[c].own, couplings_[c].h_oo);
  }
  if (!cholesky_.Factorize(h_->csc())) {
    factorized_ = false;
    return false;
  }
  factorized_ = true;
  return true;
}

bool DgsAgent::CanUpdate() const {
  if (own_keys_.empty()) return false;
  for (const auto& c : couplings_) {
    if (SlotActive(c.slot)) return true;
  }
  return false;
}

void DgsAgent::Receive(const SeparatorMessage& m) {
  const size_t per = static_cast<size_t>(bs_ * k_);
  if (m.values.size() != m.indices.size() * per) {
    throw MessageError("separator message from robot " + std::to_string(m.from_robot) + " has " +
                       std::to_string(m.values.size()) + " values for " +
                       std::to_string(m.indices.size()) + " poses");
  }
  if (neighbour_initialized_.count(m.from_robot)) {
    neighbour_initialized_[m.from_robot] = neighbour_initialized_[m.from_robot] || m.initialized;
  }
  for (size_t i = 0; i < m.indices.size(); ++i) {
    auto it = slot_index_.find(KeyOfSeparatorIndex(m.from_robot, m.indices[i]));
    if (it == slot_index_.end()) continue;  // not a pose this robot references
    slots_[it->second].value = Eigen::Map<const MatrixXd>(&m.values[i * per], bs_, k_);
  }
}

double DgsAgent::Update() {
  // Refactor when the set of usable couplings changed (flagged initialisation).
  bool changed = !factorized_;
  for (size_t c = 0; c < couplings_.size() && !changed; ++c) {
    changed = active_[c] != SlotActive(couplings_[c].slot);
  }
  if (changed && !Refactor()) {
    throw ProblemError("robot " + std::to_string(robot_) +
                       ": local system is not positive definite (no usable inter-robot edge?)");
  }
  MatrixXd rhs = g_base_;
  for (size_t c = 0; c < couplings_.size(); ++c) {
    if (!active_[c]) continue;
    const auto& cp = couplings_[c];
    rhs.middleRows(cp.own * bs_, bs_) += cp.g_o - cp.h_os * slots_[cp.slot].value;
  }
  MatrixXd y_new = cholesky_.Solve(rhs);
  if (params_.sor_gamma != 1.0) y_new = (1.0 - params_.sor_gamma) * y_ + params_.sor_gamma * y_new;
  const double change = (y_new - y_).norm();
  y_ = std::move(y_new);
  initialized_ = true;
  return change;
}

std::vector<SeparatorMessage> DgsAgent::Outgoing(uint32_t iteration, bool converged) const {
  return OutgoingOf(y_, iteration, converged);
}

std::vector<SeparatorMessage> DgsAgent::OutgoingPreconditioned(uint32_t iteration) const {
  return OutgoingOf(z_, iteration, false);
}

std::vector<SeparatorMessage> DgsAgent::OutgoingOf(const MatrixXd& values, uint32_t iteration,
                                                   bool converged) const {
  std::vector<SeparatorMessage> out;
  const int per = bs_ * k_;
  for (const auto& [n, list] : send_lists_) {
    SeparatorMessage m;
    m.from_robot = robot_;
    m.to_robot = n;
    m.stage = stage_;
    m.iteration = iteration;
    m.initialized = initialized_;
    m.converged = converged;
    m.indices.reserve(list.size());
    m.values.reserve(list.size() * per);
    for (int b : list) {
      m.indices.push_back(SeparatorIndexOfKey(own_keys_[b]));
      const MatrixXd block = values.middleRows(b * bs_, bs_);
      m.values.insert(m.values.end(), block.data(), block.data() + per);
    }
    out.push_back(std::move(m));
  }
  return out;
}

void DgsAgent::SetOwnPoses(std::vector<Pose3> poses) {
  if (poses.size() != own_poses_.size()) {
    throw ValueError("robot " + std::to_string(robot_) + ": " + std::to_string(poses.size()) +
                     " warm-start poses for " + std::to_string(own_poses_.size()) +
                     " own variables");
  }
  own_poses_ = std::move(poses);
}

void DgsAgent::Regauge(const Pose3& anchor_pose) {
  const Pose3 g = anchor_pose.Inverse();
  for (auto& p : own_poses_) p = g * p;
}

namespace {
constexpr int kPoseValues = 12;

Pose3 PoseFromValues(const double* v) {
  Pose3 p;
  p.R = Eigen::Map<const Eigen::Matrix3d>(v);
  p.t = Eigen::Map<const Eigen::Vector3d>(v + 9);
  return p;
}
}  // namespace

std::vector<SeparatorMessage> DgsAgent::OutgoingPoses(uint32_t iteration, bool initialized) const {
  std::vector<SeparatorMessage> out;
  for (const auto& [n, list] : send_lists_) {
    SeparatorMessage m;
    m.from_robot = robot_;
    m.to_robot = n;
    m.stage = DgsStage::kRefine;
    m.iteration = iteration;
    m.initialized = initialized;
    if (initialized) {
      for (int b : list) {
        m.indices.push_back(SeparatorIndexOfKey(own_keys_[b]));
        const Pose3& p = own_poses_[b];
        m.values.insert(m.values.end(), p.R.data(), p.R.data() + 9);
        m.values.insert(m.values.end(), p.t.data(), p.t.data() + 3);
      }
    }
    out.push_back(std::move(m));
  }
  return out;
}

void DgsAgent::ReceivePoses(const SeparatorMessage& m) {
  if (m.values.size() != kPoseValues * m.indices.size()) {
    throw ProblemError("warm-start poses from robot " + std::to_string(m.from_robot) + ": " +
                       std::to_string(m.values.size()) + " values for " +
                       std::to_string(m.indices.size()) + " poses");
  }
  for (size_t i = 0; i < m.indices.size(); ++i) {
    auto it = slot_index_.find(KeyOfSeparatorIndex(m.from_robot, m.indices[i]));
    if (it == slot_index_.end() || slots_[it->second].fixed) continue;
    Pose3 p = PoseFromValues(&m.values[kPoseValues * i]);
    p.R = so3::Project(p.R);  // a hostile or rounded rotation becomes the nearest one
    slots_[it->second].linpoint = p;
  }
}

bool DgsAgent::AlignTo(const std::vector<SeparatorMessage>& messages) {
  std::map<Key, Pose3> known;
  for (const auto& m : messages) {
    if (m.values.size() != kPoseValues * m.indices.size()) {
      throw ProblemError("warm-start poses from robot " + std::to_string(m.from_robot) +
                         ": wrong number of values");
    }
    for (size_t i = 0; i < m.indices.size(); ++i) {
      Pose3 p = PoseFromValues(&m.values[kPoseValues * i]);
      p.R = so3::Project(p.R);
      known[KeyOfSeparatorIndex(m.from_robot, m.indices[i])] = p;
    }
  }
  // Each factor between an own pose and a known one predicts the own pose.
  std::vector<Eigen::Vector3d> from, to;
  Eigen::Matrix3d rotations = Eigen::Matrix3d::Zero();
  for (size_t k = 0; k < factors_.size(); ++k) {
    const auto& [a, b] = ends_[k];
    if (a.own == b.own) continue;
    const Endpoint& own = a.own ? a : b;
    const Slot& slot = slots_[(a.own ? b : a).index];
    Pose3 other;
    if (slot.fixed) {
      other = Pose3();
    } else if (auto it = known.find(slot.key); it != known.end()) {
      other = it->second;
    } else {
      continue;
    }
    // T_from^-1 T_to = Z: the own pose is other Z^-1 (own = from) or other Z (own = to).
    const Pose3 predicted =
        a.own ? other * factors_[k].T_from_to.Inverse() : other * factors_[k].T_from_to;
    const Pose3& shape = own_poses_[own.index];
    from.push_back(shape.t);
    to.push_back(predicted.t);
    rotations += predicted.R * shape.R.transpose();
  }
  if (from.empty()) return false;
  const int n = static_cast<int>(from.size());
  Eigen::Matrix3Xd src(3, n), dst(3, n);
  for (int i = 0; i < n; ++i) {
    src.col(i) = from[i];
    dst.col(i) = to[i];
  }
  Pose3 c;
  const Eigen::Matrix3Xd centred = src.colwise() - src.rowwise().mean();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(centred * centred.transpose());
  const Eigen::Vector3d sv = svd.singularValues();
  if (n >= 3 && sv(1) > 1e-6 * std::max(sv(0), 1e-300) && sv(1) > 1e-4) {
    c = se3::FitRigid(src, dst).T_q_p;
  } else {
    c.R = so3::Project(rotations);
    c.t = (dst - c.R * src).rowwise().mean();
  }
  for (auto& p : own_poses_) p = c * p;
  return true;
}

Matrix6 DgsAgent::RigidMotionBasis(const Pose3& pose) {
  // A rigid motion (v, w) of the whole sub-map moves t by v + w x t and turns R into
  // Exp(w) R = R Exp(R^T w): in our tangent (dt, dtheta) that is (v - [t]x w, R^T w).
  Matrix6 z = Matrix6::Zero();
  z.topLeftCorner<3, 3>().setIdentity();
  z.topRightCorner<3, 3>() = -so3::Hat(pose.t);
  z.bottomRightCorner<3, 3>() = pose.R.transpose();
  return z;
}

double DgsAgent::PcgStart() {
  MatrixXd b = g_base_;
  for (size_t c = 0; c < couplings_.size(); ++c) {
    if (active_[c]) b.middleRows(couplings_[c].own * bs_, bs_) += couplings_[c].g_o;
  }
  x_ = MatrixXd::Zero(b.rows(), 1);
  r_ = b;
  y_ = MatrixXd::Zero(b.rows(), 1);
  z_basis_.resize(b.rows(), 6);
  for (size_t v = 0; v < own_keys_.size(); ++v) {
    z_basis_.middleRows<6>(6 * v) = RigidMotionBasis(own_poses_[v]);
  }
  return b.squaredNorm();
}

std::map<uint32_t, Matrix6> DgsAgent::CoarseRows() const {
  std::map<uint32_t, Matrix6> rows;
  MatrixXd hz(z_basis_.rows(), 6);
  for (int c = 0; c < 6; ++c) hz.col(c) = h_->Multiply(z_basis_.col(c));
  rows[robot_] = z_basis_.transpose() * hz;
  for (size_t c = 0; c < couplings_.size(); ++c) {
    if (!active_[c]) continue;
    const auto& cp = couplings_[c];
    const Slot& s = slots_[cp.slot];
    if (s.fixed) continue;  // the anchor is not a variable
    auto it = rows.emplace(s.key.robot_id, Matrix6::Zero()).first;
    it->second +=
        z_basis_.middleRows<6>(6 * cp.own).transpose() * cp.h_os * RigidMotionBasis(s.linpoint);
  }
  return rows;
}

Vector6 DgsAgent::CoarseResidual() const { return z_basis_.transpose() * r_; }

double DgsAgent::Precondition(const Vector6& c_a) {
  z_ = cholesky_.Solve(r_) + z_basis_ * c_a;
  return (r_.array() * z_.array()).sum();
}

void DgsAgent::PcgDirection(double beta) { y_ = z_ + beta * y_; }

double DgsAgent::PcgApply() {
  q_ = h_->Multiply(Eigen::Map<const Eigen::VectorXd>(y_.data(), y_.size()));
  for (size_t c = 0; c < couplings_.size(); ++c) {
    if (!active_[c]) continue;
    const auto& cp = couplings_[c];
    q_.middleRows(cp.own * bs_, bs_) += cp.h_os * slots_[cp.slot].value;
  }
  return (y_.array() * q_.array()).sum();
}

double DgsAgent::PcgStep(double alpha) {
  x_ += alpha * y_;
  r_ -= alpha * q_;
  return r_.squaredNorm();
}

void DgsAgent::FinishStage() {
  if (stage_ == DgsStage::kRotation) {
    for (size_t v = 0; v < own_keys_.size(); ++v) {
      own_poses_[v] =
          Pose3(so3::Project(y_.middleRows<3>(3 * v).transpose()), Eigen::Vector3d::Zero());
    }
    for (auto& s : slots_) {
      if (!s.fixed) s.linpoint = Pose3(so3::Project(s.value.transpose()), Eigen::Vector3d::Zero());
    }
    return;
  }
  saved_own_ = own_poses_;
  for (auto& s : slots_) s.saved = s.linpoint;
  for (size_t v = 0; v < own_keys_.size(); ++v) {
    own_poses_[v] = Retract(own_poses_[v], y_.middleRows<6>(6 * v));
  }
  for (auto& s : slots_) {
    if (!s.fixed) s.linpoint = Retract(s.linpoint, s.value.col(0).head<6>());
  }
}

void DgsAgent::RevertStep() {
  own_poses_ = saved_own_;
  for (auto& s : slots_) s.linpoint = s.saved;
}

double DgsAgent::LocalCost() const {
  double cost = 0.0;
  for (size_t k = 0; k < factors_.size(); ++k) {
    const auto& f = factors_[k];
    if (f.from.robot_id != robot_) continue;
    cost += FactorCost(Objective::kChordal, f, PoseOf(ends_[k].first), PoseOf(ends_[k].second));
  }
  return cost;
}

}  // namespace rendezvous::optimizer
