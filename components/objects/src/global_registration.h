// Global (initial-guess-free) registration: FPFH descriptors + pre-rejective RANSAC over
// descriptor correspondences (PCL behind a PCL-free header).
#pragma once

#include <cstdint>
#include <vector>

#include "cloud_ops.h"
#include "rendezvous/interfaces/se3.h"

namespace rendezvous::objects {

struct GlobalRegistrationParams {
  double feature_radius_m = 0.1;       ///< FPFH neighbourhood
  double max_correspondence_m = 0.05;  ///< inlier distance inside RANSAC
  int iterations = 20000;
  int correspondence_randomness = 3;
  double similarity = 0.85;
  double inlier_fraction = 0.5;  ///< of the source points, for a hypothesis to count
  int restarts = 2;
  uint64_t seed = 1;
};

/// Candidate transforms T_target_source (one per restart that converged), best first by
/// RANSAC inlier count. Needs normals for both clouds.
std::vector<Pose3> GlobalRegistrationCandidates(const Points& source, const Points& source_normals,
                                                const Points& target, const Points& target_normals,
                                                const GlobalRegistrationParams& params);

}  // namespace rendezvous::objects
