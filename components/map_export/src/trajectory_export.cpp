#include "rendezvous/map_export/trajectory_export.h"

#include <algorithm>
#include <fstream>
#include <limits>
#include <set>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/graph_io.h"
#include "rendezvous/interfaces/trajectory_io.h"

namespace rendezvous::map_export {

std::size_t WriteRobotTum(const PoseGraph& estimate, uint32_t robot, const std::string& path,
                          const StampOf& stamp_of) {
  std::vector<size_t> rows;
  for (size_t i = 0; i < estimate.NumVariables(); ++i) {
    const Key& k = estimate.KeyAt(i);
    if (k.kind == KeyKind::kPose && k.robot_id == robot && estimate.HasEstimate(i)) {
      rows.push_back(i);
    }
  }
  std::sort(rows.begin(), rows.end(),
            [&](size_t a, size_t b) { return estimate.KeyAt(a).index < estimate.KeyAt(b).index; });

  Trajectory trajectory;
  for (size_t i : rows) {
    const Key& key = estimate.KeyAt(i);
    const double stamp = stamp_of ? stamp_of(key) : static_cast<double>(key.index);
    trajectory.push_back({stamp, estimate.Estimate(i)});
  }
  WriteTum(path, trajectory);
  return rows.size();
}

std::vector<std::string> WriteTeamTum(const PoseGraph& estimate, const std::string& dir,
                                      const StampOf& stamp_of) {
  std::set<uint32_t> robots;
  for (const Key& k : estimate.keys()) {
    if (k.kind == KeyKind::kPose) robots.insert(k.robot_id);
  }
  std::vector<std::string> paths;
  for (uint32_t r : robots) {
    paths.push_back(dir + "/robot" + std::to_string(r) + ".tum");
    WriteRobotTum(estimate, r, paths.back(), stamp_of);
  }
  return paths;
}

void WriteTeamG2o(const PoseGraph& estimate, const std::string& path) {
  PoseGraph poses;
  for (size_t i = 0; i < estimate.NumVariables(); ++i) {
    const Key& k = estimate.KeyAt(i);
    if (k.kind != KeyKind::kPose) continue;
    if (estimate.HasEstimate(i)) {
      poses.AddVariable(k, estimate.Estimate(i));
    } else {
      poses.AddVariable(k);
    }
  }
  for (const RelativePoseFactor& f : estimate.factors()) {
    if (f.from.kind == KeyKind::kPose && f.to.kind == KeyKind::kPose) poses.AddFactor(f);
  }
  WriteG2o(poses, path, G2oKeyFormat::kGtsamSymbol);
}

}  // namespace rendezvous::map_export
