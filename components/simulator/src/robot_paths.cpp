// Robot paths of the object world: lawnmower lanes per cell, detours to the hub.
#include <algorithm>
#include <cmath>

#include "object_world_internal.h"

namespace rendezvous::simulator {

GridShape RobotGrid(int num_robots) {
  GridShape g;
  g.cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(num_robots)) - 1e-9));
  g.rows = (num_robots + g.cols - 1) / g.cols;
  return g;
}

namespace {

double Sign(double x) { return x > 1e-9 ? 1.0 : (x < -1e-9 ? -1.0 : 0.0); }

// Point of a 2D vector by axis index, for code written once for lanes along x or along y.
Eigen::Vector2d Point(int a, double along_a, double along_b) {
  Eigen::Vector2d p;
  p[a] = along_a;
  p[1 - a] = along_b;
  return p;
}

}  // namespace

std::vector<Eigen::Vector2d> RobotWaypoints(const ObjectWorldParams& p, int robot) {
  const GridShape g = RobotGrid(p.num_robots);
  const int col = robot % g.cols, row = robot / g.cols;
  const Eigen::Vector2d size(p.room_x_m / g.cols, p.room_y_m / g.rows);
  const Eigen::Vector2d lo(col * size.x(), row * size.y()), hi = lo + size;
  const Eigen::Vector2d room_center(p.room_x_m / 2, p.room_y_m / 2);
  const int cells[2] = {g.cols, g.rows};
  const int index[2] = {col, row};

  // Lanes stay wall_margin from walls and half a corridor from the neighbouring cells.
  Eigen::Vector2d lane_lo, lane_hi;
  for (int a = 0; a < 2; ++a) {
    lane_lo[a] = lo[a] + (index[a] == 0 ? p.wall_margin_m : p.corridor_width_m / 2);
    lane_hi[a] = hi[a] - (index[a] == cells[a] - 1 ? p.wall_margin_m : p.corridor_width_m / 2);
  }
  // The hub is the point of the cell's border nearest the room's centre: neighbours share it.
  Eigen::Vector2d hub = room_center.cwiseMax(lo).cwiseMin(hi);
  if ((hub - room_center).norm() < 1e-9) {  // the centre lies inside this cell: nearest side
    const double d[4] = {hub.x() - lo.x(), hi.x() - hub.x(), hub.y() - lo.y(), hi.y() - hub.y()};
    const int side = static_cast<int>(std::min_element(d, d + 4) - d);
    if (side == 0) hub.x() = lo.x();
    if (side == 1) hub.x() = hi.x();
    if (side == 2) hub.y() = lo.y();
    if (side == 3) hub.y() = hi.y();
  }
  const Eigen::Vector2d cell_center = 0.5 * (lo + hi);
  Eigen::Vector2d stop;
  for (int a = 0; a < 2; ++a) stop[a] = hub[a] + p.hub_offset_m * Sign(cell_center[a] - hub[a]);

  // Neighbouring cells alternate the lane direction (a checkerboard), so that neighbours reach
  // the hub along different corridors and are near each other only close to it.
  const int a = (col + row) % 2 == 0 ? 0 : 1, b = 1 - a;
  // Lanes progress along b from the side far from the hub; each starts at a's outer end.
  const bool b_up = std::abs(hub[b] - lane_lo[b]) >= std::abs(hub[b] - lane_hi[b]);
  const double b_first = b_up ? lane_lo[b] : lane_hi[b], b_last = b_up ? lane_hi[b] : lane_lo[b];
  const bool a_up = std::abs(hub[a] - lane_hi[a]) <= std::abs(hub[a] - lane_lo[a]);
  const double a_inner = a_up ? lane_hi[a] : lane_lo[a], a_outer = a_up ? lane_lo[a] : lane_hi[a];
  const double span = std::abs(b_last - b_first);
  const int lanes =
      span < 1e-9 ? 1 : static_cast<int>(std::ceil(span / p.lane_spacing_m - 1e-9)) + 1;

  // Detours leave from the inner ends of even lanes, spread over the run, the last one late.
  std::vector<int> inner_lanes;
  for (int i = 0; i < lanes; i += 2) inner_lanes.push_back(i);
  std::vector<bool> detour(lanes, false);
  const int visits = p.num_robots > 1 ? std::min<int>(p.hub_visits, inner_lanes.size()) : 0;
  for (int j = 0; j < visits; ++j) {
    detour[inner_lanes[(j + 1) * inner_lanes.size() / visits - 1]] = true;
  }

  std::vector<Eigen::Vector2d> w;
  for (int i = 0; i < lanes; ++i) {
    const double bi = lanes == 1 ? b_first : b_first + (b_last - b_first) * i / (lanes - 1);
    const bool inward = i % 2 == 0;
    w.push_back(Point(a, inward ? a_outer : a_inner, bi));
    w.push_back(Point(a, inward ? a_inner : a_outer, bi));
    if (detour[i]) {
      // Out along the lane into the corridor, along the corridor to the stop, and back.
      w.push_back(Point(a, stop[a], bi));
      w.push_back(Point(a, stop[a], stop[b]));
      w.push_back(Point(a, stop[a], bi));
      w.push_back(Point(a, a_inner, bi));
    }
  }
  // Drop repeated points (a detour whose stop lies on the lane).
  std::vector<Eigen::Vector2d> out;
  for (const auto& q : w) {
    if (out.empty() || (q - out.back()).norm() > 1e-9) out.push_back(q);
  }
  return out;
}

std::vector<Pose3> SampleKeyframes(const std::vector<Eigen::Vector2d>& waypoints, double spacing_m,
                                   double max_turn_rad) {
  std::vector<Pose3> out;
  if (waypoints.empty()) return out;
  auto heading_to = [&](size_t i) {
    const Eigen::Vector2d d = waypoints[i + 1] - waypoints[i];
    return std::atan2(d.y(), d.x());
  };
  double yaw = waypoints.size() > 1 ? heading_to(0) : 0.0;
  Eigen::Vector2d at = waypoints[0];
  out.push_back(Pose3::FromPlanar(at.x(), at.y(), yaw));
  for (size_t i = 0; i + 1 < waypoints.size(); ++i) {
    const double target = heading_to(i);
    const double turn = std::remainder(target - yaw, 2 * M_PI);
    const int turn_steps = static_cast<int>(std::ceil(std::abs(turn) / max_turn_rad - 1e-9));
    for (int s = 1; s <= turn_steps; ++s) {
      out.push_back(Pose3::FromPlanar(at.x(), at.y(), yaw + turn * s / turn_steps));
    }
    yaw = target;
    const Eigen::Vector2d from = waypoints[i], to = waypoints[i + 1];
    const int steps = static_cast<int>(std::ceil((to - from).norm() / spacing_m - 1e-9));
    for (int s = 1; s <= steps; ++s) {
      at = from + (to - from) * (static_cast<double>(s) / steps);
      out.push_back(Pose3::FromPlanar(at.x(), at.y(), yaw));
    }
  }
  return out;
}

}  // namespace rendezvous::simulator
