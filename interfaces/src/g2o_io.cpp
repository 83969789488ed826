// g2o reader and writer: VERTEX_SE3:QUAT / EDGE_SE3:QUAT, and VERTEX_SE2 / EDGE_SE2 lifted to 3D.
#include <Eigen/Cholesky>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/graph_io.h"
#include "text_records.h"

namespace rendezvous {
namespace {

using text::ExpectFieldCount;
using text::Fail;
using text::kQuaternionNormTolerance;
using text::ParseDouble;
using text::SplitFields;
using text::Where;

constexpr int kPlanarAxes[3] = {0, 1, 5};  // x, y, yaw in the 6D tangent order

uint64_t ParseId(std::string_view s, const Where& w) {
  uint64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) {
    Fail(w, "bad vertex id '" + std::string(s) + "'");
  }
  return v;
}

Key KeyOfId(uint64_t id, const G2oReadOptions& options, const Where& w) {
  if (options.key_format == G2oKeyFormat::kPlain) return Key::Pose(options.default_robot, id);
  try {
    return KeyFromGtsamSymbol(id, options.default_robot);
  } catch (const ValueError&) {
    Fail(w, "vertex id " + std::to_string(id) + " is not a GTSAM symbol (top byte not a letter)");
  }
}

// Parses fields[first..first+7) = x y z qx qy qz qw.
Pose3 ParsePose3(const std::vector<std::string_view>& f, size_t first, const Where& w) {
  double v[7];
  for (int k = 0; k < 7; ++k) v[k] = ParseDouble(f[first + k], w);
  const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
  if (std::abs(1.0 - q.norm()) > kQuaternionNormTolerance) {
    Fail(w, "quaternion norm " + std::to_string(q.norm()) + " is not 1");
  }
  return Pose3::FromQuaternion(q, Eigen::Vector3d(v[0], v[1], v[2]));
}

// Reads the upper triangle (row-major) of an n x n symmetric matrix.
template <int N>
Eigen::Matrix<double, N, N> ParseInformation(const std::vector<std::string_view>& f, size_t first,
                                             const Where& w) {
  Eigen::Matrix<double, N, N> m;
  size_t k = first;
  for (int i = 0; i < N; ++i) {
    for (int j = i; j < N; ++j) m(i, j) = m(j, i) = ParseDouble(f[k++], w);
  }
  return m;
}

template <typename M>
bool IsPositiveDefinite(const M& m) {
  return Eigen::LLT<typename M::PlainObject>(m).info() == Eigen::Success;
}

// The isotropic weights (and SE-Sync) use only the translation and rotation blocks, so those
// must be positive definite. cubicle.g2o has 5021 edges whose translation-rotation coupling makes
// the whole matrix indefinite; dropping the coupling there keeps the SE-Sync objective and its F*
// unchanged and gives solvers that use the full matrix a valid one.
void CheckInformation(Matrix6* info, const Where& w) {
  if (IsPositiveDefinite(*info)) return;  // the common case: one factorisation
  if (!IsPositiveDefinite(info->topLeftCorner<3, 3>())) {
    Fail(w, "translation block of the information matrix is not positive definite");
  }
  if (!IsPositiveDefinite(info->bottomRightCorner<3, 3>())) {
    Fail(w, "rotation block of the information matrix is not positive definite");
  }
  info->topRightCorner<3, 3>().setZero();
  info->bottomLeftCorner<3, 3>().setZero();
}

struct Vertex {
  Key key;
  Pose3 pose;
};

// Where an edge came from, for the missing-vertex check after all lines are read.
struct EdgeSource {
  uint64_t from_id, to_id;
  int line;
};

std::string ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in || std::filesystem::is_directory(path)) throw IoError("cannot open file " + path);
  in.seekg(0, std::ios::end);
  std::string text(static_cast<size_t>(in.tellg()), '\0');
  in.seekg(0);
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (!in) throw IoError("cannot read file " + path);
  return text;
}

void AppendNumber(std::string* out, double v) {
  char buf[32];
  // Shortest representation that reads back to the same double.
  const auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), v);
  out->push_back(' ');
  out->append(buf, end);
}

void AppendId(std::string* out, uint64_t id) {
  out->push_back(' ');
  out->append(std::to_string(id));
}

}  // namespace

PoseGraph ReadG2o(const std::string& path, const G2oReadOptions& options) {
  return ReadG2oText(ReadWholeFile(path), path, options);
}

PoseGraph ReadG2o(std::istream& in, const std::string& source, const G2oReadOptions& options) {
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw IoError("cannot read " + source);
  return ReadG2oText(buffer.str(), source, options);
}

PoseGraph ReadG2oText(const std::string& text, const std::string& path,
                      const G2oReadOptions& options) {
  std::vector<Vertex> vertices;
  std::vector<RelativePoseFactor> factors;
  std::vector<EdgeSource> sources;
  // Reserving avoids copying the (large) factors while the vector grows.
  size_t edge_lines = !text.empty() && text[0] == 'E';
  for (size_t i = text.find("\nE"); i != std::string::npos; i = text.find("\nE", i + 1)) {
    ++edge_lines;
  }
  factors.reserve(edge_lines);
  sources.reserve(edge_lines);
  std::unordered_map<Key, int, KeyHash> vertex_line;
  std::vector<std::string_view> f;
  f.reserve(32);

  int line_no = 0;
  for (size_t pos = 0; pos < text.size();) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    SplitFields(std::string_view(text).substr(pos, end - pos), &f);
    pos = end + 1;
    ++line_no;
    if (f.empty() || f[0][0] == '#') continue;
    const Where w{path, line_no};
    const std::string_view tag = f[0];

    if (tag == "VERTEX_SE3:QUAT" || tag == "VERTEX_SE2") {
      const bool planar = tag == "VERTEX_SE2";
      ExpectFieldCount(f, planar ? 4 : 8, w);
      const uint64_t id = ParseId(f[1], w);
      const Key key = KeyOfId(id, options, w);
      const auto [it, inserted] = vertex_line.emplace(key, line_no);
      if (!inserted) {
        Fail(w, "duplicate vertex id " + std::to_string(id) + " (first defined on line " +
                    std::to_string(it->second) + ")");
      }
      const Pose3 pose = planar ? Pose3::FromPlanar(ParseDouble(f[2], w), ParseDouble(f[3], w),
                                                    ParseDouble(f[4], w))
                                : ParsePose3(f, 2, w);
      vertices.push_back({key, pose});
    } else if (tag == "EDGE_SE3:QUAT" || tag == "EDGE_SE2") {
      const bool planar = tag == "EDGE_SE2";
      ExpectFieldCount(f, planar ? 11 : 30, w);
      const EdgeSource source{ParseId(f[1], w), ParseId(f[2], w), line_no};
      if (source.from_id == source.to_id) {
        Fail(w, "edge connects vertex " + std::to_string(source.from_id) + " to itself");
      }
      RelativePoseFactor& factor = factors.emplace_back();
      factor.from = KeyOfId(source.from_id, options, w);
      factor.to = KeyOfId(source.to_id, options, w);
      factor.planar = planar;
      if (planar) {
        factor.T_from_to =
            Pose3::FromPlanar(ParseDouble(f[3], w), ParseDouble(f[4], w), ParseDouble(f[5], w));
        factor.information = LiftPlanarInformation(ParseInformation<3>(f, 6, w));
      } else {
        factor.T_from_to = ParsePose3(f, 3, w);
        factor.information = ParseInformation<6>(f, 10, w);
      }
      CheckInformation(&factor.information, w);
      factor.ComputeIsotropicWeights();
      sources.push_back(source);
    } else if (tag == "FIX") {
      continue;  // gauge fixing is the solver's business
    } else {
      Fail(w, "unknown tag '" + std::string(tag) + "'");
    }
  }

  // Files without vertices are initialised elsewhere. In distributed-mapper files a robot's
  // inter-robot edges point at the other robot's poses, which that file does not define: only
  // robots that have vertices in the file must have all of theirs.
  std::unordered_set<uint32_t> robots_with_vertices;
  for (const auto& v : vertices) robots_with_vertices.insert(v.key.robot_id);
  for (size_t i = 0; i < factors.size(); ++i) {
    const EdgeSource& s = sources[i];
    for (const auto& [key, id] :
         {std::pair{factors[i].from, s.from_id}, std::pair{factors[i].to, s.to_id}}) {
      if (robots_with_vertices.count(key.robot_id) && !vertex_line.count(key)) {
        Fail({path, s.line}, "edge references missing vertex " + std::to_string(id));
      }
    }
  }

  PoseGraph graph;
  for (const auto& v : vertices) graph.AddVariable(v.key, v.pose);
  graph.mutable_factors().reserve(factors.size());
  for (const auto& factor : factors) graph.AddFactor(factor);
  return graph;
}

void WriteG2o(const PoseGraph& graph, const std::string& path, G2oKeyFormat key_format,
              int vertices_of_robot) {
  if (key_format == G2oKeyFormat::kAuto) {
    const auto robots = graph.RobotIds();
    const bool single = robots.empty() || (robots.size() == 1 && robots[0] == 0);
    key_format = single ? G2oKeyFormat::kPlain : G2oKeyFormat::kGtsamSymbol;
  }
  // Ids per variable; plain ids drop the robot, so they must not collide.
  std::unordered_map<Key, uint64_t, KeyHash> ids;
  std::unordered_set<uint64_t> used;
  for (const Key& key : graph.keys()) {
    const uint64_t id = key_format == G2oKeyFormat::kPlain ? key.index : GtsamSymbolFromKey(key);
    if (!used.insert(id).second) {
      throw ValueError("WriteG2o: variable " + key.ToString() + " collides with id " +
                       std::to_string(id) + "; use G2oKeyFormat::kGtsamSymbol");
    }
    ids.emplace(key, id);
  }

  const bool planar = graph.IsPlanar();
  std::string out;
  out.reserve(64 * graph.NumVariables() + 256 * graph.NumFactors());
  for (size_t i = 0; i < graph.NumVariables(); ++i) {
    if (vertices_of_robot >= 0 &&
        graph.KeyAt(i).robot_id != static_cast<uint32_t>(vertices_of_robot)) {
      continue;
    }
    const Pose3 pose = graph.HasEstimate(i) ? graph.Estimate(i) : Pose3();
    out.append(planar ? "VERTEX_SE2" : "VERTEX_SE3:QUAT");
    AppendId(&out, ids.at(graph.KeyAt(i)));
    if (planar) {
      for (double v : {pose.t.x(), pose.t.y(), pose.Yaw()}) AppendNumber(&out, v);
    } else {
      const Eigen::Quaterniond q = pose.Quaternion();
      for (double v : {pose.t.x(), pose.t.y(), pose.t.z(), q.x(), q.y(), q.z(), q.w()}) {
        AppendNumber(&out, v);
      }
    }
    out.push_back('\n');
  }
  for (const auto& factor : graph.factors()) {
    const Pose3& T = factor.T_from_to;
    const Matrix6& info = factor.information;
    out.append(planar ? "EDGE_SE2" : "EDGE_SE3:QUAT");
    AppendId(&out, ids.at(factor.from));
    AppendId(&out, ids.at(factor.to));
    if (planar) {
      for (double v : {T.t.x(), T.t.y(), T.Yaw()}) AppendNumber(&out, v);
      for (int i = 0; i < 3; ++i) {
        for (int j = i; j < 3; ++j) AppendNumber(&out, info(kPlanarAxes[i], kPlanarAxes[j]));
      }
    } else {
      const Eigen::Quaterniond q = T.Quaternion();
      for (double v : {T.t.x(), T.t.y(), T.t.z(), q.x(), q.y(), q.z(), q.w()}) {
        AppendNumber(&out, v);
      }
      for (int i = 0; i < 6; ++i) {
        for (int j = i; j < 6; ++j) AppendNumber(&out, info(i, j));
      }
    }
    out.push_back('\n');
  }

  std::ofstream file(path, std::ios::binary);
  if (!file) throw IoError("cannot write file " + path);
  file << out;
  if (!file.flush()) throw IoError("cannot write file " + path);
}

}  // namespace rendezvous
