// Segment-to-object matching by IoU over point indices.
#include "segment_match.h"

#include <algorithm>

namespace rendezvous::eval {

std::map<uint32_t, std::vector<uint32_t>> MosdObjects(const discovery::Cloud& cloud) {
  std::map<uint32_t, std::vector<uint32_t>> objects;
  for (size_t i = 0; i < cloud.labels.size() && i < cloud.size(); ++i) {
    if (cloud.labels[i] >= 10 && cloud.points[i].allFinite()) {
      objects[cloud.labels[i] / 10].push_back(static_cast<uint32_t>(i));
    }
  }
  return objects;
}

double Iou(const std::vector<uint32_t>& a, const std::vector<uint32_t>& b) {
  size_t i = 0, j = 0, common = 0;
  while (i < a.size() && j < b.size()) {
    if (a[i] < b[j]) {
      ++i;
    } else if (b[j] < a[i]) {
      ++j;
    } else {
      ++common;
      ++i;
      ++j;
    }
  }
  const size_t uni = a.size() + b.size() - common;
  return uni ? static_cast<double>(common) / uni : 0.0;
}

MatchScore MatchSegments(const std::vector<discovery::Segment>& segments,
                         const std::map<uint32_t, std::vector<uint32_t>>& objects,
                         double threshold) {
  MatchScore score;
  score.num_objects = objects.size();
  score.num_segments = segments.size();
  std::vector<char> segment_matched(segments.size(), 0);
  for (const auto& [id, points] : objects) {
    double best = 0.0;
    for (size_t s = 0; s < segments.size(); ++s) {
      const double iou = Iou(segments[s].indices, points);
      best = std::max(best, iou);
      if (iou >= threshold) segment_matched[s] = 1;
    }
    score.best_iou.push_back(best);
    score.objects_found += best >= threshold ? 1 : 0;
  }
  score.segments_matched =
      static_cast<size_t>(std::count(segment_matched.begin(), segment_matched.end(), 1));
  return score;
}

}  // namespace rendezvous::eval
