// Object-map metrics: mapped objects assigned one-to-one to true objects of their class, with
// position RMSE over the assigned pairs, precision and recall.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace rendezvous::eval {

struct ObjectMatchParams {
  double gate_m = 1.0;  ///< m, a mapped and a true object farther apart are never matched

  bool IsValid(std::string* why) const;
};

/// An object's class and position, both lists in the same (world) frame.
struct ClassifiedPoint {
  uint32_t class_id = 0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
};

struct ObjectMatch {
  std::vector<int> truth_of_mapped;  ///< per mapped object: its true object's index, or -1
  std::vector<double> error_m;       ///< per mapped object: distance to it, or to the nearest
                                     ///< true object of its class when unmatched (inf: none)
  std::size_t matched = 0;           ///< assigned pairs
  double rmse_m = 0.0;               ///< over the assigned pairs; 0 when there are none
  double precision = 0.0;            ///< matched / mapped; 0 when nothing was mapped
  double recall = 0.0;               ///< matched / true objects; 0 when there are none
};

/// Assigns mapped to true objects of the same class one-to-one by the Hungarian method on
/// Euclidean distance, gated at params.gate_m (most pairs, then least summed distance; see
/// SolveAssignment). A second mapped object of one true object, or one without a true object
/// within the gate, is a false positive; a true object without a mapped one a false negative.
/// Summing distances rather than squared distances is the choice of CLEAR MOT's MOTP
/// (Bernardin & Stiefelhagen, "Evaluating Multiple Object Tracking Performance", 2008).
/// Throws ConfigError for invalid params.
ObjectMatch MatchObjects(const std::vector<ClassifiedPoint>& mapped,
                         const std::vector<ClassifiedPoint>& truth,
                         const ObjectMatchParams& params = {});

}  // namespace rendezvous::eval
