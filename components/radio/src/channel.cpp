#include "rendezvous/radio/channel.h"

#include <algorithm>
#include <cmath>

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

double Number(const Json& j, const std::string& where) {
  if (j.type() != Json::Type::kNumber || !std::isfinite(j.AsNumber())) throw ConfigError(where, "expected a finite number");
  return j.AsNumber();
}

const Json& Field(const Json& j, const char* name, const std::string& where) {
  const Json* f = j.Find(name);
  if (!f) throw ConfigError(where + "." + name, "is required");
  return *f;
}

uint32_t RobotId(const Json& j, const std::string& where) {
  const double r = Number(j, where);
  if (r < 0 || r > 1e6 || r != std::floor(r)) throw ConfigError(where, "expected a robot id (integer >= 0)");
  return static_cast<uint32_t>(r);
}

}  // namespace

Channel Channel::FromFile(const std::string& path, double range_m) {
  const Json root = ReadJsonFile(path);
  if (const Json* links = root.Find("links")) {
    std::vector<ScheduledLink> out;
    size_t i = 0;
    for (const Json& l : links->items()) {
      const std::string where = path + ": links[" + std::to_string(i++) + "]";
      const Json& robots = Field(l, "robots", where);
      if (robots.type() != Json::Type::kArray || robots.items().size() != 2) throw ConfigError(where + ".robots", "expected two robot ids");
      ScheduledLink s;
      s.robot_a = RobotId(robots.items()[0], where + ".robots[0]");
      s.robot_b = RobotId(robots.items()[1], where + ".robots[1]");
      s.start_s = Number(Field(l, "start_s", where), where + ".start_s");
      s.end_s = Number(Field(l, "end_s", where), where + ".end_s");
      if (!(s.end_s > s.start_s)) throw ConfigError(where + ".end_s", "must be after start_s");
      out.push_back(s);
    }
    return FromSchedule(std::move(out));
  }
  const double r = range_m > 0 ? range_m : Number(Field(root, "range_m", path), path + ": range_m");
  if (!(r > 0)) throw ConfigError(path + ": range_m", "must be > 0");
  std::map<uint32_t, PositionTrack> tracks;
  size_t i = 0;
  for (const Json& t : Field(root, "tracks", path).items()) {
    const std::string where = path + ": tracks[" + std::to_string(i++) + "]";
    const uint32_t robot = RobotId(Field(t, "robot", where), where + ".robot");
    PositionTrack track;
    for (const Json& x : Field(t, "t_s", where).items()) track.t_s.push_back(Number(x, where + ".t_s"));
    for (const Json& p : Field(t, "position", where).items()) {
      if (p.type() != Json::Type::kArray || p.items().size() != 3) throw ConfigError(where + ".position", "expected [x, y, z]");
      track.position.emplace_back(Number(p.items()[0], where + ".position"), Number(p.items()[1], where + ".position"),
                                  Number(p.items()[2], where + ".position"));
    }
    if (track.t_s.empty() || track.t_s.size() != track.position.size()) {
      throw ConfigError(where, "t_s and position must be non-empty and of one length");
    }
    for (size_t k = 1; k < track.t_s.size(); ++k) {
      if (!(track.t_s[k] > track.t_s[k - 1])) throw ConfigError(where + ".t_s", "must increase");
    }
    if (!tracks.emplace(robot, std::move(track)).second) throw ConfigError(where + ".robot", "repeats robot " + std::to_string(robot));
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

void WriteChannelFile(const std::map<uint32_t, PositionTrack>& tracks, double range_m, const std::string& path) {
  Json root;
  root["range_m"] = range_m;
  Json list = Json::Array();
  for (const auto& [robot, track] : tracks) {
    Json t;
    t["robot"] = robot;
    Json ts = Json::Array(), ps = Json::Array();
    for (size_t k = 0; k < track.t_s.size(); ++k) {
      ts.Push(track.t_s[k]);
      Json p = Json::Array();
      for (int i = 0; i < 3; ++i) p.Push(track.position[k][i]);
      ps.Push(p);
    }
    t["t_s"] = ts;
    t["position"] = ps;
    list.Push(t);
  }
  root["tracks"] = list;
  WriteJsonFile(root, path);
}

}  // namespace rendezvous::radio
