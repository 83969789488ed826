#include "team_conversions.h"

#include <algorithm>
#include <cmath>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::optimizer {

namespace {

constexpr size_t kMaxRobots = 1024;

uint64_t Ns(double t) { return static_cast<uint64_t>(std::llround(std::max(t, 0.0) * 1e9)); }

std::vector<msg::dds_::PairVersion_> PutPairs(const std::vector<PairVersion>& v) {
  std::vector<msg::dds_::PairVersion_> out;
  for (const auto& p : v) {
    msg::dds_::PairVersion_ q;
    q.a(p.a);
    q.b(p.b);
    q.count(p.count);
    q.hash(p.hash);
    out.push_back(q);
  }
  return out;
}

std::vector<PairVersion> GetPairs(const std::vector<msg::dds_::PairVersion_>& v,
                                  const std::string& where) {
  if (v.size() > kMaxRobots * kMaxRobots) throw Error(where + ": too many pairs");
  std::vector<PairVersion> out;
  for (size_t i = 0; i < v.size(); ++i) {
    if (v[i].a() == v[i].b())
      throw Error(where + "[" + std::to_string(i) + "]: a robot paired with itself");
    out.push_back({v[i].a(), v[i].b(), v[i].count(), v[i].hash()});
  }
  return out;
}

std::vector<uint32_t> Robots(const std::vector<uint32_t>& v, const std::string& where) {
  if (v.size() > kMaxRobots)
    throw Error(where + ": more than " + std::to_string(kMaxRobots) + " robots");
  std::vector<uint32_t> s = v;
  std::sort(s.begin(), s.end());
  if (std::adjacent_find(s.begin(), s.end()) != s.end())
    throw Error(where + ": a robot appears twice");
  return v;
}

}  // namespace

msg::dds_::TeamBeacon_ ToIdl(const TeamBeacon& b) {
  msg::dds_::TeamBeacon_ m;
  m.robot_id(b.robot);
  m.stamp_ns(Ns(b.t_s));
  m.links_up(b.links_up);
  m.constraints(PutPairs(b.constraints));
  m.graph_version(b.graph_version);
  m.in_run(b.in_run);
  m.run(b.run);
  m.has_estimate(b.has_estimate);
  m.declined(b.declined);
  return m;
}

TeamBeacon FromIdl(const msg::dds_::TeamBeacon_& m) {
  const std::string where = "TeamBeacon_ from robot " + std::to_string(m.robot_id());
  TeamBeacon b;
  b.robot = m.robot_id();
  b.t_s = static_cast<double>(m.stamp_ns()) * 1e-9;
  b.links_up = Robots(m.links_up(), where + ": links_up");
  std::sort(b.links_up.begin(), b.links_up.end());
  b.constraints = GetPairs(m.constraints(), where + ": constraints");
  for (const auto& p : b.constraints) {
    if (p.a != b.robot) throw Error(where + ": constraints: a must be the sender");
  }
  b.graph_version = m.graph_version();
  b.in_run = m.in_run();
  b.run = m.run();
  b.has_estimate = m.has_estimate();
  b.declined = m.declined();
  return b;
}

msg::dds_::TeamRun_ ToIdl(const TeamRunCall& c) {
  msg::dds_::TeamRun_ m;
  m.robot_id(c.coordinator);
  m.run(c.run);
  m.stamp_ns(Ns(c.t_s));
  m.team(c.team);
  m.order(c.order);
  m.pairs(PutPairs(c.pairs));
  m.warm(c.warm);
  return m;
}

TeamRunCall FromIdl(const msg::dds_::TeamRun_& m) {
  const std::string where =
      "TeamRun_ " + std::to_string(m.run()) + " from robot " + std::to_string(m.robot_id());
  TeamRunCall c;
  c.coordinator = m.robot_id();
  c.run = m.run();
  c.t_s = static_cast<double>(m.stamp_ns()) * 1e-9;
  c.team = Robots(m.team(), where + ": team");
  c.order = Robots(m.order(), where + ": order");
  if (c.team.size() < 2) throw Error(where + ": team: fewer than 2 robots");
  if (!std::is_sorted(c.team.begin(), c.team.end()) || c.team.front() != c.coordinator) {
    throw Error(where + ": team: must be ascending and start with the coordinator");
  }
  std::vector<uint32_t> sorted_order = c.order;
  std::sort(sorted_order.begin(), sorted_order.end());
  if (sorted_order != c.team) throw Error(where + ": order: not the team's robots");
  c.pairs = GetPairs(m.pairs(), where + ": pairs");
  c.warm = m.warm();
  return c;
}

}  // namespace rendezvous::optimizer
