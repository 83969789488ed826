#include "rendezvous/radio/link_model.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::radio {

bool RadioParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (team_domain > 232) return fail("team_domain must be in [0, 232]");
  if (team.empty()) return fail("team is required");
  if (bytes_per_second < 0) return fail("bytes_per_second must be >= 0");
  if (period_ms < 1) return fail("period_ms must be >= 1");
  if (!(loss >= 0 && loss < 1)) return fail("loss must be in [0, 1)");
  for (const auto& w : windows) {
    if (!(w.end_s > w.start_s)) return fail("rendezvous window end_s must be after start_s");
  }
  return true;
}

RadioParams RadioParams::FromParams(const ParamNode& n) {
  n.RequireOnlyKeys({"team_domain", "session", "team", "bytes_per_second", "period_ms", "loss",
                     "seed", "rendezvous", "epoch_unix_s", "neighbours", "wire_faults",
                     "host_address", "host_peers", "object_bridges", "condensed_bridges"});
  RadioParams p;
  p.team_domain = static_cast<uint32_t>(n.GetInt("team_domain", p.team_domain));
  p.session = n.GetString("session", p.session);
  for (long r : n.GetIntList("team", {})) p.team.push_back(static_cast<uint32_t>(r));
  p.bytes_per_second = n.GetDouble("bytes_per_second", p.bytes_per_second);
  p.period_ms = static_cast<int>(n.GetInt("period_ms", p.period_ms));
  p.loss = n.GetDouble("loss", p.loss);
  p.seed = static_cast<uint64_t>(n.GetInt("seed", 1));
  p.epoch_unix_s = n.GetDouble("epoch_unix_s", 0.0);
  p.wire_faults = WireFaults::FromParams(n.Section("wire_faults"));
  p.host_address = n.GetString("host_address", "");
  p.host_peers = n.GetStringList("host_peers", {});
  p.object_bridges = n.GetBool("object_bridges", p.object_bridges);
  p.condensed_bridges = n.GetBool("condensed_bridges", p.condensed_bridges);
  if (p.host_address.empty() && !p.host_peers.empty())
    throw ConfigError(n.Where("host_peers"), "needs host_address");
  for (long r : n.GetIntList("neighbours", {})) {
    if (r < 0) throw ConfigError(n.Where("neighbours"), "robot ids must be >= 0");
    p.neighbours.push_back(static_cast<uint32_t>(r));
  }
  if (!(p.epoch_unix_s >= 0)) throw ConfigError(n.Where("epoch_unix_s"), "must be >= 0");
  for (const ParamNode& w : n.Items("rendezvous")) {
    w.RequireOnlyKeys({"start_s", "end_s"});
    p.windows.push_back({w.RequireDouble("start_s"), w.RequireDouble("end_s")});
  }
  std::string why;
  if (!p.IsValid(&why)) throw ConfigError(n.Where(), why);
  return p;
}

LinkModel::LinkModel(uint32_t robot, const RadioParams& params)
    : robot_(robot), params_(params), rng_(params.seed) {}

bool LinkModel::LinkUp(double t_s) const {
  if (params_.windows.empty()) return true;
  for (const auto& w : params_.windows) {
    if (t_s >= w.start_s && t_s < w.end_s) return true;
  }
  return false;
}

bool LinkModel::Admit(int64_t to, uint64_t bytes, double t_s) {
  LinkStats& l = links_[to];
  if (!LinkUp(t_s) || (params_.loss > 0 && unit_(rng_) < params_.loss)) {
    ++l.dropped;
    return false;
  }
  l.bytes += bytes;
  l.messages += 1;
  if (l.first_s < 0) l.first_s = t_s;
  l.last_s = t_s;
  const size_t second = t_s > 0 ? static_cast<size_t>(t_s) : 0;
  if (second < 100000) {  // a day's worth; later samples still count in the totals
    if (l.bytes_per_second.size() <= second) l.bytes_per_second.resize(second + 1, 0);
    l.bytes_per_second[second] += bytes;
  }
  return true;
}

void LinkModel::Refused(int64_t to, uint64_t bytes, double t_s) {
  LinkStats& l = links_[to];
  l.bytes -= std::min(l.bytes, bytes);
  if (l.messages > 0) --l.messages;
  ++l.refused;
  const size_t second = t_s > 0 ? static_cast<size_t>(t_s) : 0;
  if (second < l.bytes_per_second.size())
    l.bytes_per_second[second] -= std::min(l.bytes_per_second[second], bytes);
}

Json LinkModel::LinksJson() const {
  Json out = Json::array();
  for (const auto& [to, l] : links_) {
    Json j;
    j["from"] = robot_;
    if (to < 0) {
      j["to"] = "team";
    } else {
      j["to"] = to;
    }
    j["bytes"] = l.bytes;
    j["messages"] = l.messages;
    j["dropped"] = l.dropped;
    j["refused"] = l.refused;
    j["seconds"] = l.first_s < 0 ? 0.0 : l.last_s - l.first_s;
    j["limit_bytes_per_s"] = params_.bytes_per_second;
    Json timeline = Json::array();
    for (uint64_t b : l.bytes_per_second) timeline.push_back(b);
    j["bytes_per_second_timeline"] = std::move(timeline);
    out.push_back(std::move(j));
  }
  return out;
}

}  // namespace rendezvous::radio
