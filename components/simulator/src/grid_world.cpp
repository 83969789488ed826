#include "rendezvous/simulator/grid_world.h"

#include <cmath>
#include <map>
#include <random>
#include <tuple>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::simulator {

bool GridWorldParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (num_robots < 1 || num_robots > 52) return fail("num_robots must be in [1, 52]");
  if (side < 2) return fail("side must be >= 2");
  if (!(spacing_m > 0)) return fail("spacing_m must be > 0");
  if (!(translation_sigma_m > 0)) return fail("translation_sigma_m must be > 0");
  if (!(rotation_sigma_rad > 0)) return fail("rotation_sigma_rad must be > 0");
  if (!(loop_probability >= 0 && loop_probability <= 1))
    return fail("loop_probability must be in [0, 1]");
  if (!(inter_robot_probability >= 0 && inter_robot_probability <= 1))
    return fail("inter_robot_probability must be in [0, 1]");
  return true;
}

GridWorld MakeGridWorld(const GridWorldParams& p) {
  std::string why;
  if (!p.IsValid(&why)) throw ConfigError("grid_world." + why.substr(0, why.find(' ')), why);
  std::mt19937_64 rng(p.seed);
  std::normal_distribution<double> nt(0.0, p.translation_sigma_m), nr(0.0, p.rotation_sigma_rad);
  std::uniform_real_distribution<double> u(0.0, 1.0);

  // Robots' blocks tile the x-y plane in a near-square arrangement.
  const uint32_t cols = static_cast<uint32_t>(std::ceil(std::sqrt(double(p.num_robots))));
  const int s = static_cast<int>(p.side);
  using Cell = std::tuple<int, int, int>;
  std::map<Cell, size_t> cell_to_var;
  GridWorld world;
  for (uint32_t r = 0; r < p.num_robots; ++r) {
    const int ox = static_cast<int>(r % cols) * s, oy = static_cast<int>(r / cols) * s;
    uint64_t k = 0;
    // Boustrophedon path through the block, layer by layer; the robot faces its direction of
    // travel, so headings change at every turn.
    for (int z = 0; z < s; ++z) {
      for (int yy = 0; yy < s; ++yy) {
        const int y = (z % 2 == 0) ? yy : s - 1 - yy;
        for (int xx = 0; xx < s; ++xx) {
          const int x = (yy % 2 == 0) ? xx : s - 1 - xx;
          const double yaw = (yy % 2 == 0 ? 0.0 : M_PI) + 0.1 * z;
          const Cell c{ox + x, oy + y, z};
          world.ground_truth.emplace_back(
              so3::Exp(Eigen::Vector3d(0.0, 0.0, yaw)),
              p.spacing_m * Eigen::Vector3d(std::get<0>(c), std::get<1>(c), z));
          cell_to_var[c] = world.graph.AddVariable(Key::Pose(r, k++));
        }
      }
    }
  }
  const double info_t = 1.0 / (p.translation_sigma_m * p.translation_sigma_m);
  const double info_r = 1.0 / (p.rotation_sigma_rad * p.rotation_sigma_rad);
  auto add = [&](size_t i, size_t j) {
    RelativePoseFactor f;
    f.from = world.graph.KeyAt(i);
    f.to = world.graph.KeyAt(j);
    const Pose3 rel = world.ground_truth[i].Inverse() * world.ground_truth[j];
    const Eigen::Vector3d dr(nr(rng), nr(rng), nr(rng)), dt(nt(rng), nt(rng), nt(rng));
    f.T_from_to = Pose3(rel.R * so3::Exp(dr), rel.t + dt);
    f.information = Matrix6::Zero();
    f.information.diagonal() << info_t, info_t, info_t, info_r, info_r, info_r;
    f.ComputeIsotropicWeights();
    world.graph.AddFactor(f);
  };
  // Odometry along each robot's path.
  for (size_t v = 0; v + 1 < world.graph.NumVariables(); ++v) {
    if (world.graph.KeyAt(v).robot_id == world.graph.KeyAt(v + 1).robot_id) add(v, v + 1);
  }
  // Loop closures between lattice neighbours that are not consecutive on a path.
  for (const auto& [c, i] : cell_to_var) {
    const auto [x, y, z] = c;
    for (const Cell& n : {Cell{x + 1, y, z}, Cell{x, y + 1, z}, Cell{x, y, z + 1}}) {
      auto it = cell_to_var.find(n);
      if (it == cell_to_var.end()) continue;
      const size_t j = it->second;
      const Key& a = world.graph.KeyAt(i);
      const Key& b = world.graph.KeyAt(j);
      if (a.robot_id == b.robot_id && (a.index + 1 == b.index || b.index + 1 == a.index)) continue;
      const double prob = a.robot_id == b.robot_id ? p.loop_probability : p.inter_robot_probability;
      if (u(rng) < prob) add(std::min(i, j), std::max(i, j));
    }
  }
  return world;
}

PoseGraph GridGraph(uint32_t robots, uint32_t side, uint64_t seed) {
  GridWorldParams p;
  p.num_robots = robots;
  p.side = side;
  p.seed = seed;
  return MakeGridWorld(p).graph;
}

}  // namespace rendezvous::simulator
