#include "rendezvous/optimizer/team_session.h"

#include <algorithm>
#include <set>
#include <tuple>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/optimizer/dgs_node.h"

namespace rendezvous::optimizer {

namespace {

// FNV-1a over 64-bit words.
uint64_t Mix(uint64_t h, uint64_t v) {
  for (int i = 0; i < 8; ++i) {
    h ^= (v >> (8 * i)) & 0xff;
    h *= 1099511628211ull;
  }
  return h;
}

uint64_t KeyWord(const Key& k) {
  return (static_cast<uint64_t>(k.kind) << 63) ^ (static_cast<uint64_t>(k.robot_id) << 40) ^
         k.index;
}

uint32_t Other(const RelativePoseFactor& f, uint32_t owner) {
  return f.from.robot_id == owner ? f.to.robot_id : f.from.robot_id;
}

const PairVersion* Find(const std::vector<PairVersion>& v, uint32_t b) {
  for (const auto& p : v) {
    if (p.b == b) return &p;
  }
  return nullptr;
}

}  // namespace

std::vector<PairVersion> ConstraintVersions(const PoseGraph& graph, uint32_t owner) {
  std::map<uint32_t, std::vector<std::pair<uint64_t, uint64_t>>> keys;
  for (const auto& f : graph.factors()) {
    if (!f.IsInterRobot() || (f.from.robot_id != owner && f.to.robot_id != owner)) continue;
    const uint64_t x = KeyWord(f.from), y = KeyWord(f.to);
    keys[Other(f, owner)].push_back({std::min(x, y), std::max(x, y)});
  }
  std::vector<PairVersion> out;
  for (auto& [b, k] : keys) {
    std::sort(k.begin(), k.end());
    uint64_t h = 1469598103934665603ull;
    for (const auto& [x, y] : k) h = Mix(Mix(h, x), y);
    out.push_back(
        {owner, b, static_cast<uint32_t>(k.size()), static_cast<uint32_t>(h ^ (h >> 32))});
  }
  return out;
}

bool TeamSessionParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(beacon_period_s > 0)) return fail("beacon_period_s must be > 0");
  if (!(beacon_max_age_s >= beacon_period_s))
    return fail("beacon_max_age_s must be >= beacon_period_s");
  if (!(run_timeout_s > 0)) return fail("run_timeout_s must be > 0");
  if (!(resend_s > 0)) return fail("resend_s must be > 0");
  return true;
}

TeamSessionParams TeamSessionParams::FromParams(const ParamNode& n) {
  n.RequireOnlyKeys(
      {"beacon_period_s", "beacon_max_age_s", "run_timeout_s", "resend_s", "warm_start"});
  TeamSessionParams p;
  p.beacon_period_s = n.GetDouble("beacon_period_s", p.beacon_period_s);
  p.beacon_max_age_s = n.GetDouble("beacon_max_age_s", p.beacon_max_age_s);
  p.run_timeout_s = n.GetDouble("run_timeout_s", p.run_timeout_s);
  p.resend_s = n.GetDouble("resend_s", p.resend_s);
  p.warm_start = n.GetBool("warm_start", p.warm_start);
  std::string why;
  if (!p.IsValid(&why)) throw ConfigError(n.Where(), why);
  return p;
}

TeamOptimizerParams TeamOptimizerParams::FromParams(const ParamNode& n) {
  std::set<std::string> keys = DgsParamKeys();
  keys.insert({"team", "expect_readers"});
  n.RequireOnlyKeys(keys);
  TeamOptimizerParams p;
  p.team = TeamSessionParams::FromParams(n.Section("team"));
  p.dgs = ReadDgsParams(n);
  p.expect_readers = static_cast<int>(n.GetInt("expect_readers", p.expect_readers));
  if (p.expect_readers < 0) throw ConfigError(n.Where("expect_readers"), "must be >= 0");
  return p;
}

std::optional<TeamRunCall> TeamCoordinator::Decide(const TeamBeacon& mine,
                                                   const std::map<uint32_t, TeamBeacon>& peers,
                                                   double t) {
  why_not_.clear();
  auto no = [&](const std::string& why) {
    why_not_ = why;
    return std::nullopt;
  };
  std::map<uint32_t, const TeamBeacon*> beacon = {{robot_, &mine}};
  for (uint32_t p : mine.links_up) {
    auto it = peers.find(p);
    if (it != peers.end() && t - it->second.t_s <= params_.beacon_max_age_s + 1e-9)
      beacon[p] = &it->second;
  }
  auto linked = [&](uint32_t a, uint32_t b) {
    const auto& l = beacon.at(a)->links_up;
    return std::binary_search(l.begin(), l.end(), b);
  };
  // Robots all in range of one another (the radio does not relay), greedily by id from us.
  std::vector<uint32_t> clique = {robot_};
  for (const auto& [p, b] : beacon) {
    if (p == robot_) continue;
    bool all = true;
    for (uint32_t m : clique) all = all && linked(p, m) && linked(m, p);
    if (all) clique.push_back(p);
  }
  std::sort(clique.begin(), clique.end());
  // Within it, the robots joined to us by constraints; each set must be the same at both ends.
  std::vector<PairVersion> pairs;
  std::map<uint32_t, std::set<uint32_t>> joined;
  for (size_t i = 0; i < clique.size(); ++i) {
    for (size_t j = i + 1; j < clique.size(); ++j) {
      const uint32_t a = clique[i], b = clique[j];
      const PairVersion* ab = Find(beacon.at(a)->constraints, b);
      const PairVersion* ba = Find(beacon.at(b)->constraints, a);
      if (!ab && !ba) continue;
      if (!ab || !ba || ab->count != ba->count || ab->hash != ba->hash) {
        return no("the constraints between robots " + std::to_string(a) + " and " +
                  std::to_string(b) + " are not the same at both ends yet");
      }
      pairs.push_back(*ab);
      joined[a].insert(b);
      joined[b].insert(a);
    }
  }
  std::set<uint32_t> team = {robot_};
  for (std::vector<uint32_t> todo = {robot_}; !todo.empty();) {
    const uint32_t r = todo.back();
    todo.pop_back();
    for (uint32_t q : joined[r]) {
      if (team.insert(q).second) todo.push_back(q);
    }
  }
  if (team.size() < 2) return no("no robot in range shares constraints with us");
  if (*team.begin() != robot_)
    return no("robot " + std::to_string(*team.begin()) + " coordinates this team");
  for (uint32_t m : team) {
    if (beacon.at(m)->in_run) return no("robot " + std::to_string(m) + " is still in a run");
  }
  std::vector<PairVersion> team_pairs;
  for (const auto& p : pairs) {
    if (team.count(p.a) && team.count(p.b)) team_pairs.push_back(p);
  }
  TeamRunCall call;
  call.coordinator = robot_;
  call.t_s = t;
  call.team.assign(team.begin(), team.end());
  call.pairs = team_pairs;
  std::map<uint32_t, uint32_t> versions;
  for (uint32_t m : team) versions[m] = beacon.at(m)->graph_version;
  if (last_ && last_->team == call.team && last_->pairs == call.pairs &&
      last_versions_ == versions) {
    return no("nothing changed since run " + std::to_string(last_->run));
  }
  // The Gauss-Seidel order of flagged initialisation, from the constraint counts alone.
  PoseGraph counts;
  for (const auto& p : team_pairs) {
    for (uint32_t k = 0; k < p.count; ++k) {
      RelativePoseFactor f;
      f.from = Key::Pose(p.a, 0);
      f.to = Key::Pose(p.b, 0);
      counts.EnsureVariable(f.from);
      counts.EnsureVariable(f.to);
      counts.AddFactor(f);
    }
  }
  call.order = FlaggedOrder(counts, robot_);
  for (uint32_t m : team)
    call.warm = call.warm || (params_.warm_start && beacon.at(m)->has_estimate);
  call.run = robot_ * 100000u + ++runs_;
  last_ = call;
  last_versions_ = versions;
  return call;
}

bool HoldsCallPairs(const PoseGraph& local, uint32_t robot, const TeamRunCall& call,
                    std::string* why) {
  const std::vector<PairVersion> mine = ConstraintVersions(local, robot);
  const std::set<uint32_t> team(call.team.begin(), call.team.end());
  for (const auto& p : call.pairs) {
    if (p.a != robot && p.b != robot) continue;
    const uint32_t other = p.a == robot ? p.b : p.a;
    const PairVersion* m = Find(mine, other);
    if (!m || m->count != p.count || m->hash != p.hash) {
      if (why)
        *why = "the constraints with robot " + std::to_string(other) + " differ from the call's";
      return false;
    }
  }
  for (const auto& m : mine) {
    if (!team.count(m.b)) continue;
    bool named = false;
    for (const auto& p : call.pairs)
      named = named || (std::min(p.a, p.b) == std::min(m.a, m.b) &&
                        std::max(p.a, p.b) == std::max(m.a, m.b));
    if (!named) {
      if (why) *why = "the call does not name our constraints with robot " + std::to_string(m.b);
      return false;
    }
  }
  return true;
}

std::map<Key, Pose3> WarmStart(const PoseGraph& local, uint32_t robot,
                               const std::map<Key, Pose3>& estimate) {
  std::optional<size_t> newest;
  for (size_t i = 0; i < local.NumVariables(); ++i) {
    const Key k = local.KeyAt(i);
    if (k.robot_id != robot || k.kind != KeyKind::kPose || !estimate.count(k)) continue;
    if (!newest || k.index > local.KeyAt(*newest).index) newest = i;
  }
  const Pose3 carry =
      newest ? estimate.at(local.KeyAt(*newest)) * local.Estimate(*newest).Inverse() : Pose3();
  std::map<Key, Pose3> out;
  for (size_t i = 0; i < local.NumVariables(); ++i) {
    const Key k = local.KeyAt(i);
    if (k.robot_id != robot) continue;
    auto it = estimate.find(k);
    out[k] = it != estimate.end() ? it->second : carry * local.Estimate(i);
  }
  return out;
}

PoseGraph RunGraph(const PoseGraph& local, uint32_t robot, const std::vector<uint32_t>& team) {
  const std::set<uint32_t> members(team.begin(), team.end());
  PoseGraph g;
  for (size_t i = 0; i < local.NumVariables(); ++i) {
    if (local.KeyAt(i).robot_id == robot) g.AddVariable(local.KeyAt(i), local.Estimate(i));
  }
  for (const auto& f : local.factors()) {
    const bool own_from = f.from.robot_id == robot, own_to = f.to.robot_id == robot;
    if (!own_from && !own_to) continue;
    if (!(own_from && own_to) && !members.count(Other(f, robot))) continue;
    if (!g.HasVariable(f.from)) g.AddVariable(f.from, Pose3());
    if (!g.HasVariable(f.to)) g.AddVariable(f.to, Pose3());
    g.AddFactor(f);
  }
  return g;
}

}  // namespace rendezvous::optimizer
