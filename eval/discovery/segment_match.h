// Scoring discovered segments against labelled objects (mOSD labels: 10 k + j is part j of
// object k, 0 invalid, 1-9 the table).
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

#include "rendezvous/discovery/cloud.h"
#include "rendezvous/discovery/discovery.h"

namespace rendezvous::eval {

/// Valid point indices of each labelled object, by object id k (labels 10 k .. 10 k + 9).
std::map<uint32_t, std::vector<uint32_t>> MosdObjects(const discovery::Cloud& cloud);

struct MatchScore {
  size_t num_objects = 0;
  size_t num_segments = 0;
  size_t objects_found = 0;      ///< objects with a segment of IoU >= threshold
  size_t segments_matched = 0;   ///< segments with IoU >= threshold against an object
  std::vector<double> best_iou;  ///< per object (in id order), the best IoU of any segment
  double Recall() const { return num_objects ? double(objects_found) / num_objects : 1.0; }
  double Precision() const { return num_segments ? double(segments_matched) / num_segments : 1.0; }
};

/// IoU over point indices (both sorted ascending).
double Iou(const std::vector<uint32_t>& a, const std::vector<uint32_t>& b);

/// Matches segments to objects: an object is found when a segment has IoU >= `threshold` with
/// it (with threshold >= 0.5 such matches are one-to-one).
MatchScore MatchSegments(const std::vector<discovery::Segment>& segments,
                         const std::map<uint32_t, std::vector<uint32_t>>& objects,
                         double threshold = 0.5);

}  // namespace rendezvous::eval
