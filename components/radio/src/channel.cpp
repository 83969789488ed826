#include "rendezvous/radio/channel.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/json.h"

namespace rendezvous::radio {

Eigen::Vector3d PositionTrack::At(double t) const {
  if (t_s.empty()) return Eigen::Vector3d::Zero();
  if (t <= t_s.front()) return position.front();
  if (t >= t_s.back()) return position.back();
  const size_t i = static_cast<size_t>(std::upper_bound(t_s.begin(), t_s.end(), t) - t_s.begin());
  const double a = (t - t_s[i - 1]) / (t_s[i] - t_s[i - 1]);
  return (1.0 - a) * position[i - 1] + a * position[i];
}

namespace {

uint32_t RobotId(const Json& j, const std::string& where) {
  return static_cast<uint32_t>(JsonInteger(j, where, 0, 1000000));
}

}  // namespace

Channel Channel::FromFile(const std::string& path, double range_m) {
  const Json root = ReadJsonFile(path);
  if (const Json* links = JsonFind(root, "links")) {
    std::vector<ScheduledLink> out;
    const std::string at = JsonPath(path + ":", "links");
    const Json& list = JsonArray(*links, at);
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string where = JsonPath(at, i);
      const Json& l = list[i];
      const Json& robots = JsonArray(JsonField(l, "robots", where), JsonPath(where, "robots"), 2);
      ScheduledLink s;
      s.robot_a = RobotId(robots[0], JsonPath(where, "robots") + "[0]");
      s.robot_b = RobotId(robots[1], JsonPath(where, "robots") + "[1]");
      s.start_s = JsonNumber(JsonField(l, "start_s", where), JsonPath(where, "start_s"));
      s.end_s = JsonNumber(JsonField(l, "end_s", where), JsonPath(where, "end_s"));
      if (!(s.end_s > s.start_s))
        throw ConfigError(JsonPath(where, "end_s"), "must be after start_s");
      out.push_back(s);
    }
    return FromSchedule(std::move(out));
  }
  const double r = range_m > 0
                       ? range_m
                       : JsonNumber(JsonField(root, "range_m", path + ":"), path + ": range_m");
  if (!(r > 0)) throw ConfigError(path + ": range_m", "must be > 0");
  std::map<uint32_t, PositionTrack> tracks;
  const std::string at = JsonPath(path + ":", "tracks");
  const Json& list = JsonArray(JsonField(root, "tracks", path + ":"), at);
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string where = JsonPath(at, i);
    const Json& t = list[i];
    const uint32_t robot = RobotId(JsonField(t, "robot", where), JsonPath(where, "robot"));
    PositionTrack track;
    const std::string t_at = JsonPath(where, "t_s"), p_at = JsonPath(where, "position");
    for (const Json& x : JsonArray(JsonField(t, "t_s", where), t_at))
      track.t_s.push_back(JsonNumber(x, t_at));
    for (const Json& p : JsonArray(JsonField(t, "position", where), p_at)) {
      JsonArray(p, p_at, 3);
      track.position.emplace_back(JsonNumber(p[0], p_at), JsonNumber(p[1], p_at),
                                  JsonNumber(p[2], p_at));
    }
    if (track.t_s.empty() || track.t_s.size() != track.position.size()) {
      throw ConfigError(where, "t_s and position must be non-empty and of one length");
    }
    for (size_t k = 1; k < track.t_s.size(); ++k) {
      if (!(track.t_s[k] > track.t_s[k - 1])) throw ConfigError(t_at, "must increase");
    }
    if (!tracks.emplace(robot, std::move(track)).second)
      throw ConfigError(JsonPath(where, "robot"), "repeats robot " + std::to_string(robot));
  }
  return FromTracks(std::move(tracks), r);
}

Channel Channel::FromTracks(std::map<uint32_t, PositionTrack> tracks, double range_m) {
  Channel c;
  c.tracks_ = std::move(tracks);
  c.range_m_ = range_m;
  return c;
}

Channel Channel::FromSchedule(std::vector<ScheduledLink> links) {
  Channel c;
  c.schedule_ = std::move(links);
  return c;
}

bool Channel::Up(uint32_t a, uint32_t b, double t) const {
  if (a == b) return false;
  if (!tracks_.empty()) {
    const auto ta = tracks_.find(a), tb = tracks_.find(b);
    if (ta == tracks_.end() || tb == tracks_.end()) return false;
    return (ta->second.At(t) - tb->second.At(t)).norm() < range_m_;
  }
  for (const auto& l : schedule_) {
    const bool pair = (l.robot_a == a && l.robot_b == b) || (l.robot_a == b && l.robot_b == a);
    if (pair && t >= l.start_s && t < l.end_s) return true;
  }
  return false;
}

void WriteChannelFile(const std::map<uint32_t, PositionTrack>& tracks, double range_m,
                      const std::string& path) {
  Json root;
  root["range_m"] = range_m;
  Json list = Json::array();
  for (const auto& [robot, track] : tracks) {
    Json t;
    t["robot"] = robot;
    Json ts = Json::array(), ps = Json::array();
    for (size_t k = 0; k < track.t_s.size(); ++k) {
      ts.push_back(track.t_s[k]);
      Json p = Json::array();
      for (int i = 0; i < 3; ++i) p.push_back(track.position[k][i]);
      ps.push_back(std::move(p));
    }
    t["t_s"] = std::move(ts);
    t["position"] = std::move(ps);
    list.push_back(std::move(t));
  }
  root["tracks"] = std::move(list);
  WriteJsonFile(root, path);
}

}  // namespace rendezvous::radio
