// PyFG playback (see playback.h).
#include "rendezvous/pyfg_player/playback.h"

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/pose_graph.h"

namespace rendezvous::pyfg_player {

bool PlayerParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (dataset.empty()) return fail("dataset must name a .pyfg file or its folder");
  if (expect_readers < 0) return fail("expect_readers must be >= 0");
  return true;
}

PlayerParams PlayerParams::FromParams(const ParamNode& n) {
  n.RequireOnlyKeys({"dataset", "strip_ids", "expect_readers"});
  PlayerParams p;
  p.dataset = n.RequireString("dataset");
  p.strip_ids = n.GetBool("strip_ids", p.strip_ids);
  p.expect_readers = static_cast<int>(n.GetInt("expect_readers", p.expect_readers));
  if (p.dataset.empty()) throw ConfigError(n.Where("dataset"), "must name a .pyfg file");
  if (p.expect_readers < 0) throw ConfigError(n.Where("expect_readers"), "must be >= 0");
  return p;
}

std::vector<PlayedKeyframe> MakePlayback(const PyfgDataset& d, uint32_t robot, bool strip_ids) {
  if (robot >= d.robots.size()) {
    throw ConfigError("pyfg_player", "robot " + std::to_string(robot) + " is not in " + d.path +
                                         " (" + std::to_string(d.robots.size()) + " robots)");
  }
  const PyfgRobot& r = d.robots[robot];
  std::vector<PlayedKeyframe> out(r.poses.size());
  for (size_t k = 0; k < r.poses.size(); ++k) {
    out[k].t_s = r.poses[k].stamp_s - d.start_s;
    if (k == 0) continue;
    const PyfgOdometry& o = r.odometry[k - 1];
    out[k].T_prev_this = Pose3::FromPlanar(o.dx, o.dy, o.dtheta);
    out[k].information = LiftPlanarInformation(o.covariance.inverse());
  }
  for (const PyfgLandmarkObservation& o : r.observations) {
    PlayedObservation p;
    if (!strip_ids) p.label = std::to_string(o.landmark);
    p.t_robot_landmark = o.t_robot_landmark;
    p.covariance = o.covariance;
    out[o.pose].observations.push_back(std::move(p));
  }
  return out;
}

}  // namespace rendezvous::pyfg_player
