// Reader of PyFG multi-robot factor-graph files (MarineRoboticsGroup/cora; the UTIAS MR.CLAM logs,
// Leung et al. IJRR 2011): 2D robot poses, point landmarks, odometry, robot-to-landmark positions
// and robot-to-robot ranges, each with its timestamp.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

namespace rendezvous {

/// `VERTEX_SE2 t A12 x y theta`: robot A's pose 12 (motion-capture ground truth in MR.CLAM).
struct PyfgPose {
  double stamp_s = 0.0;
  double x = 0.0, y = 0.0, theta = 0.0;  ///< T_world_robot, metres and radians
  int line = 0;
};

/// `EDGE_SE2 t A0 A1 dx dy dtheta` + 6 upper-triangular covariance entries (order x y theta):
/// odometry from pose `to - 1` to pose `to` of one robot, T_from_to in the frame of `from`.
struct PyfgOdometry {
  double stamp_s = 0.0;
  uint64_t to = 0;
  double dx = 0.0, dy = 0.0, dtheta = 0.0;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
  int line = 0;
};

/// `EDGE_SE2_XY t E0 L8 x y` + 3 covariance entries (xx xy yy): landmark `landmark` seen from
/// pose `pose`, its position t_robot_landmark in the robot frame.
struct PyfgLandmarkObservation {
  double stamp_s = 0.0;
  uint64_t pose = 0;
  uint64_t landmark = 0;
  Eigen::Vector2d t_robot_landmark = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity();
  int line = 0;
};

/// `EDGE_RANGE t C4 B3 range sigma`: distance between two robots' poses.
struct PyfgRange {
  double stamp_s = 0.0;
  uint32_t robot_a = 0, robot_b = 0;
  uint64_t pose_a = 0, pose_b = 0;
  double range_m = 0.0, sigma_m = 0.0;
  int line = 0;
};

struct PyfgRobot {
  char letter = 'A';
  std::vector<PyfgPose> poses;                        ///< by pose index 0..n-1
  std::vector<PyfgOdometry> odometry;                 ///< odometry[k-1] ends at pose k
  std::vector<PyfgLandmarkObservation> observations;  ///< in file order
};

struct PyfgDataset {
  std::string path;
  /// Robot id = rank of its letter among the letters with VERTEX_SE2 lines (A, B, ... -> 0, 1,
  /// ...).
  std::vector<PyfgRobot> robots;
  std::map<uint64_t, Eigen::Vector2d> landmarks;  ///< `VERTEX_XY L6 x y`: true positions
  std::vector<PyfgRange> ranges;
  double start_s = 0.0;  ///< the earliest timestamp of any record
  double end_s = 0.0;    ///< the latest
};

/// Reads a PyFG file. Keys are a robot letter (A-Z but L) and a pose index (`A12`) or `L` and a
/// landmark id (`L6`). Blank lines and `#` comments are skipped. Throws ParseError naming the
/// file, line and reason for: unknown record types, short or long lines, bad numbers, NaN/inf,
/// malformed keys, a robot letter without VERTEX_SE2 poses, pose indices that are not 0..n-1 or
/// repeat, poses whose time goes backwards, odometry that does not join pose k-1 to pose k (or
/// repeats, or a pose k > 0 without it), covariances that are not positive definite, ranges or
/// sigmas <= 0, references to missing poses, duplicate landmarks. Throws IoError if the file
/// cannot be read.
PyfgDataset ReadPyfg(const std::string& path);
/// As above, from a stream; `source` names it in messages (and becomes the dataset's path).
PyfgDataset ReadPyfg(std::istream& in, const std::string& source);

/// The PyFG file to use for `path`: `path` itself when it is a file, else the only `*.pyfg` in
/// the folder `path` (mrclam5a.pyfg when there are several and it is one of them). Throws
/// IoError naming the folder when there is none or the choice is ambiguous.
std::string FindPyfgFile(const std::string& path);

}  // namespace rendezvous
