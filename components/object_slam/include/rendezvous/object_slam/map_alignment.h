// Inter-robot loop closures through objects: two robots' object lists (class, pose,
// covariance in each robot's own odometry frame) are aligned robustly, and every object both
// mapped becomes an inter-robot constraint between the two landmarks.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rendezvous/interfaces/params.h"
#include "rendezvous/interfaces/pose_graph.h"
#include "rendezvous/object_slam/symmetry.h"

namespace rendezvous::object_slam {

/// One entry of an object list as exchanged between robots.
struct SharedObject {
  uint64_t index = 0;  ///< Key::Object(robot, index) of the owner
  uint32_t class_id = 0;
  Pose3 T_odom_object;
  Matrix6 covariance = Matrix6::Identity();
  Eigen::Vector3d extent = Eigen::Vector3d::Zero();
};

struct MapAlignmentParams {
  double inlier_distance_m = 0.5;  ///< a candidate pair agrees with a hypothesis within this
  double inlier_angle_rad = 0.35;  ///< and with its rotation (up to the class symmetry) within this
  int min_inliers = 3;             ///< distinct objects needed to accept an alignment
  double max_tilt_rad = 0.3;       ///< hypotheses tilting gravity more than this are dropped
  double constraint_sigma_t_m = 0.05;  ///< floor of an object-object constraint's sigma
  double constraint_sigma_r_rad = 0.05;

  bool IsValid(std::string* why) const;
  static MapAlignmentParams FromParams(const ParamNode& node);
};

struct ObjectPair {
  uint64_t a = 0, b = 0;                ///< indices of the two robots' objects
  Matrix3 R_a_b = Matrix3::Identity();  ///< object frame b in object frame a (symmetry element)
};

/// How AlignObjectMaps ended.
enum class MapAlignmentTermination {
  kAligned,        ///< at least min_inliers objects agree on one transform
  kNoCandidates,   ///< no class mapped by both robots: nothing to pair
  kTooFewInliers,  ///< the best hypothesis explains fewer than min_inliers objects
};
/// "aligned", "no_candidates", "too_few_inliers" (for logs).
std::string ToString(MapAlignmentTermination termination);

struct MapAlignmentSummary {
  MapAlignmentTermination termination = MapAlignmentTermination::kNoCandidates;
  std::string message;  ///< the counts behind the termination (empty when aligned)
  Pose3 T_a_b;          ///< robot b's odometry frame in robot a's
  std::vector<ObjectPair> inliers;
  int candidates = 0;
};

/// Robust map alignment in the spirit of Lazaro et al. (IROS 2013, Sec. IV-C): every candidate
/// pair (same class) hypothesises the transformation that makes it exact; the hypothesis most
/// candidates agree with wins (optimizer::ConsensusSearch; each object used once), then it is
/// refined on its inliers by least squares (se3::FitRigid on the positions). Aligned with at
/// least min_inliers objects.
/// Throws ProblemError for an object whose class has no entry in symmetry_of_class.
MapAlignmentSummary AlignObjectMaps(const std::vector<SharedObject>& a,
                                    const std::vector<SharedObject>& b,
                                    const std::vector<YawSymmetry>& symmetry_of_class,
                                    const MapAlignmentParams& params = {});

/// The inter-robot factors of an alignment that ended kAligned (none otherwise):
/// Key::Object(robot_a, pair.a) -> Key::Object(robot_b, pair.b) with zero translation and the
/// pair's symmetry rotation; the information is the inverse of both objects' summed covariances
/// (floored). Throws ProblemError when the alignment names an object missing from a or b.
std::vector<RelativePoseFactor> ObjectConstraints(
    uint32_t robot_a, const std::vector<SharedObject>& a, uint32_t robot_b,
    const std::vector<SharedObject>& b, const MapAlignmentSummary& alignment,
    const std::vector<YawSymmetry>& symmetry_of_class, const MapAlignmentParams& params = {});

}  // namespace rendezvous::object_slam
