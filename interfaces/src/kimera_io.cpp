// Kimera-Multi / dpgo_ros reader: robotK/measurements.csv with isotropic kappa/tau weights.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string_view>
#include <vector>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/graph_io.h"
#include "text_records.h"

namespace rendezvous {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kHeader =
    "robot_src,pose_src,robot_dst,pose_dst,qx,qy,qz,qw,tx,ty,tz,kappa,tau,is_known_inlier,weight";
constexpr size_t kNumColumns = 15;
using text::Fail;
using text::kQuaternionNormTolerance;
using text::SameMeasurement;
using text::Where;

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

template <typename T>
T ParseNumber(std::string_view s, const char* column, const Where& w) {
  s = Trim(s);
  T v{};
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) {
    Fail(w, std::string("bad value '") + std::string(s) + "' in column " + column);
  }
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(v)) Fail(w, std::string("non-finite value in column ") + column);
  }
  return v;
}

}  // namespace

std::vector<RelativePoseFactor> ReadKimeraMeasurements(std::istream& in, const std::string& path) {
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw IoError("cannot read " + path);
  const std::string text = buffer.str();

  std::vector<RelativePoseFactor> factors;
  std::vector<std::string_view> cols;
  bool seen_header = false;
  int line_no = 0;
  for (size_t pos = 0; pos < text.size();) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::string_view line = Trim(std::string_view(text).substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    const Where w{path, line_no};
    if (!seen_header) {
      if (line != kHeader) Fail(w, "expected the header line '" + std::string(kHeader) + "'");
      seen_header = true;
      continue;
    }

    cols.clear();
    for (size_t start = 0;;) {
      const size_t comma = line.find(',', start);
      cols.push_back(line.substr(start, comma == std::string_view::npos ? comma : comma - start));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    if (cols.size() != kNumColumns) {
      Fail(w, "expected " + std::to_string(kNumColumns) + " columns, got " +
                  std::to_string(cols.size()));
    }
    RelativePoseFactor f;
    f.from = Key::Pose(ParseNumber<uint32_t>(cols[0], "robot_src", w),
                       ParseNumber<uint64_t>(cols[1], "pose_src", w));
    f.to = Key::Pose(ParseNumber<uint32_t>(cols[2], "robot_dst", w),
                     ParseNumber<uint64_t>(cols[3], "pose_dst", w));
    if (f.from == f.to) Fail(w, "measurement connects " + f.from.ToString() + " to itself");
    const Eigen::Quaterniond q(
        ParseNumber<double>(cols[7], "qw", w), ParseNumber<double>(cols[4], "qx", w),
        ParseNumber<double>(cols[5], "qy", w), ParseNumber<double>(cols[6], "qz", w));
    if (std::abs(1.0 - q.norm()) > kQuaternionNormTolerance) {
      Fail(w, "quaternion norm " + std::to_string(q.norm()) + " is not 1");
    }
    const Eigen::Vector3d t(ParseNumber<double>(cols[8], "tx", w),
                            ParseNumber<double>(cols[9], "ty", w),
                            ParseNumber<double>(cols[10], "tz", w));
    const double kappa = ParseNumber<double>(cols[11], "kappa", w);
    const double tau = ParseNumber<double>(cols[12], "tau", w);
    if (kappa <= 0.0 || tau <= 0.0) Fail(w, "kappa and tau must be positive");
    // Validated but not stored: the factor has no inlier flag or robust weight.
    ParseNumber<int>(cols[13], "is_known_inlier", w);
    ParseNumber<double>(cols[14], "weight", w);

    f.T_from_to = Pose3::FromQuaternion(q, t);
    f.information.setZero();
    f.information.diagonal() << tau, tau, tau, 2 * kappa, 2 * kappa, 2 * kappa;
    f.ComputeIsotropicWeights();
    // The formulas give these back only up to rounding; keep the file's values exactly.
    f.kappa = kappa;
    f.tau = tau;
    factors.push_back(f);
  }
  if (!seen_header) Fail({path, 1}, "empty file, expected the header line");
  return factors;
}

namespace {

// One csv file's factors, in file order.
std::vector<RelativePoseFactor> ReadMeasurementsCsv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot open file " + path);
  return ReadKimeraMeasurements(in, path);
}

}  // namespace

PoseGraph ReadKimeraMultiFolder(const std::string& dir) {
  if (!fs::is_directory(dir)) throw IoError("cannot open folder " + dir);
  std::map<uint64_t, std::string> files;  // robot folder number -> csv, in numeric order
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_directory() || name.size() <= 5 || name.compare(0, 5, "robot") != 0) continue;
    const std::string digits = name.substr(5);
    if (!std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      continue;
    }
    files[std::stoull(digits)] = (entry.path() / "measurements.csv").string();
  }
  if (files.empty()) throw IoError("no robotK/measurements.csv in " + dir);

  // An inter-robot row is written by both robots. Drop a row when an identical one came from
  // another file (each earlier row absorbs one copy), so repeats within one file survive.
  struct Kept {
    RelativePoseFactor factor;
    uint64_t file;
    bool absorbed_copy = false;
  };
  std::vector<Kept> kept;
  std::multimap<std::pair<Key, Key>, size_t> inter_robot;  // (from, to) -> index in kept
  for (const auto& [folder, path] : files) {
    const uint64_t robot_folder = folder;  // lambdas cannot capture structured bindings (clang)
    for (const auto& f : ReadMeasurementsCsv(path)) {
      if (f.IsInterRobot()) {
        const auto range = inter_robot.equal_range({f.from, f.to});
        const auto copy = std::find_if(range.first, range.second, [&](const auto& item) {
          const Kept& k = kept[item.second];
          return k.file != robot_folder && !k.absorbed_copy && SameMeasurement(k.factor, f);
        });
        if (copy != range.second) {
          kept[copy->second].absorbed_copy = true;
          continue;
        }
        inter_robot.emplace(std::pair{f.from, f.to}, kept.size());
      }
      kept.push_back({f, robot_folder});
    }
  }

  // Variables sorted by key, so each robot's poses form one contiguous block.
  std::set<Key> keys;
  for (const auto& k : kept) keys.insert({k.factor.from, k.factor.to});
  PoseGraph graph;
  for (const Key& key : keys) graph.AddVariable(key);
  for (const auto& k : kept) graph.AddFactor(k.factor);
  return graph;
}

}  // namespace rendezvous
