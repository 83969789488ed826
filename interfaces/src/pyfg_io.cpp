// PyFG reader (see pyfg_io.h).
#include "rendezvous/interfaces/pyfg_io.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>

#include "rendezvous/interfaces/errors.h"
#include "text_records.h"

namespace rendezvous {
namespace {

using text::ExpectFieldCount;
using text::Fail;
using text::ParseDouble;
using text::SplitFields;
using text::Where;

// A key: one letter and a decimal index ("A12", "L6").
struct PyfgKey {
  char letter = 'A';
  uint64_t index = 0;
};

PyfgKey ParseKey(std::string_view s, const Where& w) {
  PyfgKey k;
  if (s.size() < 2 || s[0] < 'A' || s[0] > 'Z')
    Fail(w, "bad key '" + std::string(s) + "' (a letter A-Z and an index, e.g. A12)");
  k.letter = s[0];
  const auto [end, ec] = std::from_chars(s.data() + 1, s.data() + s.size(), k.index);
  if (ec != std::errc() || end != s.data() + s.size())
    Fail(w, "bad key '" + std::string(s) + "' (a letter A-Z and an index, e.g. A12)");
  return k;
}

PyfgKey ParseRobotKey(std::string_view s, const Where& w) {
  const PyfgKey k = ParseKey(s, w);
  if (k.letter == 'L') Fail(w, "'" + std::string(s) + "' is a landmark, not a robot pose");
  return k;
}

PyfgKey ParseLandmarkKey(std::string_view s, const Where& w) {
  const PyfgKey k = ParseKey(s, w);
  if (k.letter != 'L') Fail(w, "'" + std::string(s) + "' is not a landmark key (L<id>)");
  return k;
}

template <int N>
Eigen::Matrix<double, N, N> ParseCovariance(const std::vector<std::string_view>& f, size_t first,
                                            const Where& w) {
  Eigen::Matrix<double, N, N> m;
  size_t k = first;
  for (int i = 0; i < N; ++i) {
    for (int j = i; j < N; ++j) m(i, j) = m(j, i) = ParseDouble(f[k++], w);
  }
  if (Eigen::LLT<Eigen::Matrix<double, N, N>>(m).info() != Eigen::Success)
    Fail(w, "covariance is not positive definite");
  return m;
}

// Records of one robot letter, before the letters are numbered.
struct Pending {
  std::map<uint64_t, PyfgPose> poses;
  std::map<uint64_t, PyfgOdometry> odometry;  // by `to`
  std::vector<PyfgLandmarkObservation> observations;
};

struct PendingRange {
  PyfgRange range;
  char a = 'A', b = 'A';
};

}  // namespace

PyfgDataset ReadPyfg(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot open " + path);
  return ReadPyfg(in, path);
}

PyfgDataset ReadPyfg(std::istream& in, const std::string& path) {
  std::map<char, Pending> pending;
  std::vector<PendingRange> ranges;
  std::map<char, int> first_use;  // letter -> first line naming it, for unknown robots
  PyfgDataset d;
  d.path = path;
  bool any_stamp = false;
  auto stamp = [&](double t) {
    d.start_s = any_stamp ? std::min(d.start_s, t) : t;
    d.end_s = any_stamp ? std::max(d.end_s, t) : t;
    any_stamp = true;
  };
  std::string text;
  int line_no = 0;
  while (std::getline(in, text)) {
    ++line_no;
    const std::vector<std::string_view> f = SplitFields(text);
    if (f.empty() || f[0][0] == '#') continue;
    const Where w{path, line_no};
    const std::string_view tag = f[0];
    if (tag == "VERTEX_SE2") {
      ExpectFieldCount(f, 5, w);
      PyfgPose p;
      p.stamp_s = ParseDouble(f[1], w);
      const PyfgKey k = ParseRobotKey(f[2], w);
      p.x = ParseDouble(f[3], w);
      p.y = ParseDouble(f[4], w);
      p.theta = ParseDouble(f[5], w);
      p.line = line_no;
      if (!pending[k.letter].poses.emplace(k.index, p).second)
        Fail(w, "duplicate pose " + std::string(f[2]));
      stamp(p.stamp_s);
    } else if (tag == "VERTEX_XY") {
      ExpectFieldCount(f, 3, w);
      const PyfgKey k = ParseLandmarkKey(f[1], w);
      const Eigen::Vector2d p(ParseDouble(f[2], w), ParseDouble(f[3], w));
      if (!d.landmarks.emplace(k.index, p).second)
        Fail(w, "duplicate landmark " + std::string(f[1]));
    } else if (tag == "EDGE_SE2") {
      ExpectFieldCount(f, 12, w);
      PyfgOdometry o;
      o.stamp_s = ParseDouble(f[1], w);
      const PyfgKey a = ParseRobotKey(f[2], w), b = ParseRobotKey(f[3], w);
      if (a.letter != b.letter)
        Fail(w, "EDGE_SE2 between two robots (" + std::string(f[2]) + ", " + std::string(f[3]) +
                    ") is not odometry");
      if (b.index != a.index + 1)
        Fail(w, "EDGE_SE2 " + std::string(f[2]) + " " + std::string(f[3]) +
                    ": odometry must join pose k-1 to pose k (loop closures are not supported)");
      o.to = b.index;
      o.dx = ParseDouble(f[4], w);
      o.dy = ParseDouble(f[5], w);
      o.dtheta = ParseDouble(f[6], w);
      o.covariance = ParseCovariance<3>(f, 7, w);
      o.line = line_no;
      first_use.emplace(a.letter, line_no);
      if (!pending[a.letter].odometry.emplace(o.to, o).second)
        Fail(w, "second odometry edge into " + std::string(f[3]));
      stamp(o.stamp_s);
    } else if (tag == "EDGE_SE2_XY") {
      ExpectFieldCount(f, 8, w);
      PyfgLandmarkObservation o;
      o.stamp_s = ParseDouble(f[1], w);
      const PyfgKey a = ParseRobotKey(f[2], w), l = ParseLandmarkKey(f[3], w);
      o.pose = a.index;
      o.landmark = l.index;
      o.t_robot_landmark = Eigen::Vector2d(ParseDouble(f[4], w), ParseDouble(f[5], w));
      o.covariance = ParseCovariance<2>(f, 6, w);
      o.line = line_no;
      first_use.emplace(a.letter, line_no);
      pending[a.letter].observations.push_back(o);
      stamp(o.stamp_s);
    } else if (tag == "EDGE_RANGE") {
      ExpectFieldCount(f, 5, w);
      PendingRange r;
      r.range.stamp_s = ParseDouble(f[1], w);
      const PyfgKey a = ParseRobotKey(f[2], w), b = ParseRobotKey(f[3], w);
      if (a.letter == b.letter) Fail(w, "EDGE_RANGE between poses of one robot");
      r.a = a.letter;
      r.b = b.letter;
      r.range.pose_a = a.index;
      r.range.pose_b = b.index;
      r.range.range_m = ParseDouble(f[4], w);
      r.range.sigma_m = ParseDouble(f[5], w);
      if (!(r.range.range_m > 0)) Fail(w, "range must be > 0");
      if (!(r.range.sigma_m > 0)) Fail(w, "sigma must be > 0");
      r.range.line = line_no;
      first_use.emplace(a.letter, line_no);
      first_use.emplace(b.letter, line_no);
      ranges.push_back(r);
      stamp(r.range.stamp_s);
    } else {
      Fail(w, "unknown record type '" + std::string(tag) + "'");
    }
  }
  if (in.bad()) throw IoError("cannot read " + path);

  // Robots are the letters with poses; number them in letter order.
  std::map<char, uint32_t> id_of;
  for (const auto& [letter, p] : pending) {
    if (!p.poses.empty()) id_of.emplace(letter, static_cast<uint32_t>(id_of.size()));
  }
  for (const auto& [letter, line] : first_use) {
    if (!id_of.count(letter))
      Fail({path, line}, std::string("unknown robot '") + letter + "' (no VERTEX_SE2 poses)");
  }
  for (const auto& [letter, id] : id_of) {
    Pending& p = pending[letter];
    PyfgRobot r;
    r.letter = letter;
    for (const auto& [index, pose] : p.poses) {
      if (index != r.poses.size())
        Fail({path, pose.line}, std::string("pose ") + letter + std::to_string(index) +
                                    ": poses of a robot must be numbered 0..n-1 (missing " +
                                    letter + std::to_string(r.poses.size()) + ")");
      if (!r.poses.empty() && pose.stamp_s < r.poses.back().stamp_s)
        Fail({path, pose.line},
             std::string("pose ") + letter + std::to_string(index) + ": time goes backwards");
      r.poses.push_back(pose);
    }
    for (const auto& [to, o] : p.odometry) {
      if (to >= r.poses.size())
        Fail({path, o.line},
             std::string("odometry into missing pose ") + letter + std::to_string(to));
    }
    for (uint64_t k = 1; k < r.poses.size(); ++k) {
      auto it = p.odometry.find(k);
      if (it == p.odometry.end())
        Fail({path, r.poses[k].line}, std::string("pose ") + letter + std::to_string(k) +
                                          " has no odometry from pose " + letter +
                                          std::to_string(k - 1));
      r.odometry.push_back(it->second);
    }
    for (const auto& o : p.observations) {
      if (o.pose >= r.poses.size())
        Fail({path, o.line},
             std::string("observation from missing pose ") + letter + std::to_string(o.pose));
    }
    r.observations = std::move(p.observations);
    d.robots.push_back(std::move(r));
  }
  for (PendingRange& r : ranges) {
    r.range.robot_a = id_of.at(r.a);
    r.range.robot_b = id_of.at(r.b);
    if (r.range.pose_a >= d.robots[r.range.robot_a].poses.size() ||
        r.range.pose_b >= d.robots[r.range.robot_b].poses.size())
      Fail({path, r.range.line}, "range to a missing pose");
    d.ranges.push_back(r.range);
  }
  if (d.robots.empty()) Fail({path, line_no}, "no robot poses (VERTEX_SE2) in the file");
  return d;
}

std::string FindPyfgFile(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_regular_file(path, ec)) return path;
  if (!fs::is_directory(path, ec))
    throw IoError(path + ": neither a .pyfg file nor a folder holding one");
  std::vector<std::string> found;
  for (const auto& e : fs::directory_iterator(path, ec)) {
    if (e.is_regular_file() && e.path().extension() == ".pyfg") found.push_back(e.path().string());
  }
  std::sort(found.begin(), found.end());
  if (found.size() == 1) return found[0];
  for (const auto& f : found) {
    if (fs::path(f).filename() == "mrclam5a.pyfg") return f;
  }
  if (found.empty()) throw IoError(path + ": no .pyfg file in this folder");
  std::ostringstream s;
  s << path << ": " << found.size() << " .pyfg files, name one (";
  for (size_t i = 0; i < found.size(); ++i) s << (i ? ", " : "") << fs::path(found[i]).filename();
  s << ")";
  throw IoError(s.str());
}

}  // namespace rendezvous
