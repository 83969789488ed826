// Readers and writers of stamped trajectories: TUM, KITTI, g2o vertices and EuRoC ASL csv.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "rendezvous/interfaces/se3.h"

namespace rendezvous {

/// One pose of a trajectory: T_world_body at time `stamp` (seconds, or an index for formats
/// without time).
struct StampedPose {
  double stamp = 0.0;
  Pose3 pose;
};
using Trajectory = std::vector<StampedPose>;

// Every reader skips blank lines and lines starting with '#', and throws ParseError naming
// the source, the 1-based line and the reason for: a wrong column count, a field that is not a
// number, NaN/inf, a quaternion with |1 - |q|| > 1e-3 (kept ones are normalised), or a KITTI
// rotation that is not orthonormal within 1e-3 (kept ones are projected onto SO(3)). The path
// overloads throw IoError when the file cannot be opened; `source` only names the stream in
// messages.

/// TUM RGB-D format: `t tx ty tz qx qy qz qw` per line, whitespace separated.
Trajectory ReadTum(const std::string& path);
Trajectory ReadTum(std::istream& in, const std::string& source);
void WriteTum(const std::string& path, const Trajectory& trajectory);
void WriteTum(std::ostream& out, const Trajectory& trajectory);

/// KITTI odometry format: the 12 entries of the 3x4 matrix [R t] row-major per line. The stamp
/// of pose k is k, or line k of `times_path` (one time in seconds per line, as KITTI's
/// times.txt) when that is given; a times file with a different number of entries than poses
/// throws ParseError naming the times file.
Trajectory ReadKitti(const std::string& path, const std::string& times_path = "");
Trajectory ReadKitti(std::istream& in, const std::string& source);
/// One stamp per line (KITTI times.txt).
std::vector<double> ReadStamps(std::istream& in, const std::string& source);
void WriteKitti(const std::string& path, const Trajectory& trajectory);
void WriteKitti(std::ostream& out, const Trajectory& trajectory);

/// The vertices of a g2o file: `VERTEX_SE3:QUAT id x y z qx qy qz qw` and `VERTEX_SE2 id x y th`
/// (lifted to 3D about z). Other lines (edges, landmarks, FIX) are ignored. Poses are sorted by
/// id and the stamp is the rank of the id (0, 1, ...): ids can be GTSAM symbols that a double
/// cannot hold exactly. Duplicate ids throw ParseError.
Trajectory ReadG2oVertices(const std::string& path);
Trajectory ReadG2oVertices(std::istream& in, const std::string& source);
/// Writes `VERTEX_SE3:QUAT k ...` with k the index in the trajectory.
void WriteG2oVertices(const std::string& path, const Trajectory& trajectory);
void WriteG2oVertices(std::ostream& out, const Trajectory& trajectory);

/// EuRoC / ASL ground-truth csv: `timestamp[ns], px, py, pz, qw, qx, qy, qz[, more columns]`,
/// comma separated, header starting with '#'. Stamps are converted to seconds.
Trajectory ReadEurocCsv(const std::string& path);
Trajectory ReadEurocCsv(std::istream& in, const std::string& source);

}  // namespace rendezvous
