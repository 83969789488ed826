// Multi-robot graph loading: per-robot g2o folders, format dispatch, and splitting into robots.
#include <algorithm>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/graph_io.h"
#include "text_records.h"

namespace rendezvous {
namespace {

namespace fs = std::filesystem;

bool IsNumber(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// Per-robot files N.g2o in numeric order (fullGraph.g2o and other names are not robots).
std::map<uint64_t, std::string> RobotG2oFiles(const std::string& dir) {
  std::map<uint64_t, std::string> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const fs::path& p = entry.path();
    if (entry.is_regular_file() && p.extension() == ".g2o" && IsNumber(p.stem().string())) {
      files[std::stoull(p.stem().string())] = p.string();
    }
  }
  return files;
}

}  // namespace

PoseGraph ReadG2oFolder(const std::string& dir) {
  if (!fs::is_directory(dir)) throw IoError("cannot open folder " + dir);
  const auto files = RobotG2oFiles(dir);
  if (files.empty()) throw IoError("no per-robot g2o files (0.g2o, 1.g2o, ...) in " + dir);
  std::vector<PoseGraph> parts;
  for (const auto& [robot, path] : files) {
    // Plain ids in file N belong to robot N; GTSAM symbols carry their own robot.
    parts.push_back(ReadG2o(path, {G2oKeyFormat::kAuto, static_cast<uint32_t>(robot)}));
  }

  PoseGraph graph;
  // Vertices first, so each robot's poses stay together; a vertex in several files keeps the
  // estimate of the first.
  for (const auto& part : parts) {
    for (size_t i = 0; i < part.NumVariables(); ++i) {
      if (part.HasEstimate(i) && !graph.HasVariable(part.KeyAt(i))) {
        graph.AddVariable(part.KeyAt(i), part.Estimate(i));
      }
    }
  }
  // An inter-robot edge is written by both robots. Drop an edge when an identical one came from
  // another file (each earlier edge absorbs one copy), so repeats within one file survive.
  struct Seen {
    const RelativePoseFactor* factor;
    size_t part;
    bool absorbed_copy = false;
  };
  std::multimap<std::pair<Key, Key>, Seen> inter_robot;
  for (size_t p = 0; p < parts.size(); ++p) {
    for (const auto& f : parts[p].factors()) {
      if (f.IsInterRobot()) {
        const auto range = inter_robot.equal_range({f.from, f.to});
        const auto copy = std::find_if(range.first, range.second, [&](auto& item) {
          const Seen& s = item.second;
          return s.part != p && !s.absorbed_copy && text::SameMeasurement(*s.factor, f);
        });
        if (copy != range.second) {
          copy->second.absorbed_copy = true;
          continue;
        }
        inter_robot.emplace(std::pair{f.from, f.to}, Seen{&f, p});
      }
      graph.AddFactor(f);
    }
  }
  return graph;
}

namespace {

PoseGraph LoadAnyLayout(const std::string& path) {
  if (fs::is_regular_file(path)) return ReadG2o(path);
  if (!fs::is_directory(path)) throw IoError("no such file or folder: " + path);
  if (fs::exists(fs::path(path) / "robot0" / "measurements.csv")) {
    return ReadKimeraMultiFolder(path);
  }
  if (!RobotG2oFiles(path).empty()) return ReadG2oFolder(path);
  throw IoError(path +
                " is neither a folder of per-robot g2o files (0.g2o, ...) nor a Kimera-Multi "
                "folder (robot0/measurements.csv, ...)");
}

}  // namespace

PoseGraph LoadGraph(const std::string& path) {
  PoseGraph graph = LoadAnyLayout(path);
  // An empty file (or one of comments only) is not a graph of 0 poses that optimises to cost 0.
  if (graph.NumVariables() == 0) throw ParseError(path, 1, "no vertex or edge: an empty graph");
  return graph;
}

PoseGraph SplitIntoRobots(const PoseGraph& graph, uint32_t num_robots) {
  const size_t n = graph.NumVariables();
  if (num_robots == 0 || num_robots > n) {
    throw ValueError("SplitIntoRobots: cannot split " + std::to_string(n) + " variables into " +
                     std::to_string(num_robots) + " robots");
  }
  std::vector<size_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](size_t a, size_t b) { return graph.KeyAt(a) < graph.KeyAt(b); });

  // Block sizes differ by at most one; the first n % num_robots blocks get the extra variable.
  PoseGraph split;
  std::unordered_map<Key, Key, KeyHash> new_key;
  const size_t base = n / num_robots, extra = n % num_robots;
  size_t next = 0;
  for (uint32_t robot = 0; robot < num_robots; ++robot) {
    const size_t size = base + (robot < extra ? 1 : 0);
    for (size_t k = 0; k < size; ++k, ++next) {
      const size_t i = order[next];
      Key key = graph.KeyAt(i);
      key.robot_id = robot;
      new_key.emplace(graph.KeyAt(i), key);
      split.AddVariable(key,
                        graph.HasEstimate(i) ? std::optional(graph.Estimate(i)) : std::nullopt);
    }
  }
  for (RelativePoseFactor f : graph.factors()) {
    f.from = new_key.at(f.from);
    f.to = new_key.at(f.to);
    split.AddFactor(f);
  }
  return split;
}

}  // namespace rendezvous
