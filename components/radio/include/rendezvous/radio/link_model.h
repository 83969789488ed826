// The radio between robots, without DDS: when links are up (rendezvous windows), random loss,
// and per-link accounting of what was sent.
#pragma once

#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "rendezvous/interfaces/json.h"
#include "rendezvous/interfaces/params.h"
#include "rendezvous/interfaces/wire_faults.h"

namespace rendezvous::radio {

struct Window {
  double start_s = 0.0;
  double end_s = 1e9;
};

struct RadioParams {
  uint32_t team_domain = 100;     ///< DDS domain shared by the team's radios
  std::string session;            ///< partition prefix that isolates one experiment's team
  std::vector<uint32_t> team;     ///< every robot id
  double bytes_per_second = 0.0;  ///< outgoing limit of this robot's radio, 0 = unlimited
  int period_ms = 100;            ///< flow-controller period, ms
  double loss = 0.0;              ///< probability of dropping a sample, [0, 1)
  uint64_t seed = 1;              ///< loss randomness
  std::vector<Window> windows;    ///< rendezvous windows (empty: always up)
  /// Robots this radio sends solver iterates to. Each gets its own team-domain writer on the
  /// partition "<session>/iterates_to_<id>", and this radio reads only "<session>/iterates_to_
  /// <own id>", so no radio receives (and acknowledges) the iterates of links it is not on:
  /// traffic grows with the edges, not with the square of the team. Empty: one writer on the
  /// robot's own partition and every radio filters by addressee (small teams, tests).
  std::vector<uint32_t> neighbours;
  /// Bridge object lists and loop closures (rt/rendezvous/object_map, loop_closures). Each
  /// bridge is a writer and a reader on both domains; on the team domain every other radio
  /// discovers and matches them, so a team that never sends these samples (graph teams) turns
  /// them off: 49 radios then announce 4 team endpoints fewer each.
  bool object_bridges = true;
  /// Bridge the condensed-measurement requests and answers (matched_nodes, condensed_graph):
  /// only the `condensed` method sends them.
  bool condensed_bridges = true;
  /// Unix time (s) the windows count from, shared by every process of an experiment so that
  /// the radios and the robots agree on the clock; 0: this radio's own start.
  double epoch_unix_s = 0.0;
  /// Faults on every datagram of the team-domain participant (section `wire_faults`); the
  /// reliable protocol repairs them, unlike `loss`, which drops whole samples.
  WireFaults wire_faults;
  /// Several hosts (experiment hosts.mode: netns): the team participant talks on this address of
  /// the robot's own network namespace and finds the other robots' `host_peers` by unicast.
  /// Empty: localhost.
  std::string host_address;
  std::vector<std::string> host_peers;

  bool IsValid(std::string* why) const;
  /// Reads the "radio" section; throws ConfigError naming the field.
  static RadioParams FromParams(const ParamNode& node);
};

/// Link key: to = -1 for samples addressed to the whole team (statuses).
struct LinkStats {
  uint64_t bytes = 0;
  uint64_t messages = 0;
  uint64_t dropped = 0;
  uint64_t refused = 0;  ///< admitted but refused by DDS (not sent)
  double first_s = -1.0;
  double last_s = -1.0;
  /// Bytes admitted per whole second of the radio's clock (index = floor(t_s)), for plots of
  /// bytes over time.
  std::vector<uint64_t> bytes_per_second;
};

class LinkModel {
 public:
  LinkModel(uint32_t robot, const RadioParams& params);
  /// True when a rendezvous is on at `t_s` seconds after start.
  bool LinkUp(double t_s) const;
  /// Decides whether a sample of `bytes` to `to` (-1: team) leaves now, and accounts for it.
  bool Admit(int64_t to, uint64_t bytes, double t_s);
  /// Takes back an admitted sample that DDS then refused (history full past the blocking
  /// time): it was never sent, so it leaves the byte and message counts and counts as refused.
  void Refused(int64_t to, uint64_t bytes, double t_s);
  /// {from, to, bytes, messages, dropped, seconds, limit_bytes_per_s} per link.
  Json LinksJson() const;
  const std::map<int64_t, LinkStats>& links() const { return links_; }

 private:
  uint32_t robot_;
  RadioParams params_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  std::map<int64_t, LinkStats> links_;
};

}  // namespace rendezvous::radio
