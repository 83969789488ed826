// Readers, ground-truth rules and metrics of the real-data association benchmark: YOLO boxes of
// TUM fr3_long_office_household, KITTI tracking labels, parked-car tracks, pairwise association
// scores, pixel-error statistics and a top-view SVG.
#pragma once

#include <Eigen/Core>
#include <iosfwd>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "rendezvous/association/measurement.h"
#include "rendezvous/interfaces/trajectory_io.h"

namespace rendezvous::bench::real {

/// YOLO boxes of one image, one per line: `coco_class_id x y w h score`, (x, y) the box's
/// top-left corner in 0-based pixels (the files clamp boxes to [0, 640] x [0, 480]: x + w
/// reaches 640 but x never goes below 0), w, h its size. The detection's z is the box centre
/// (x + (w - 1) / 2, y + (h - 1) / 2), pixel centres at integer coordinates as TUM's K has
/// them; no depth. Throws ParseError (source, 1-based line, reason) for a wrong column count,
/// a non-number, a class outside 0..num_classes-1, a score outside [0, 1] or a box without
/// positive size.
std::vector<association::Detection> ReadYoloBoxes(std::istream& in, const std::string& source,
                                                  int num_classes);

/// One line of a KITTI tracking label file (label_02/<seq>.txt), camera 2 coordinates.
struct KittiLabel {
  int frame = 0;
  int track = -1;  ///< -1 for DontCare
  std::string type;
  double truncated = 0.0;
  int occluded = 0;
  Eigen::Vector4d box = Eigen::Vector4d::Zero();  ///< x1 y1 x2 y2, pixels
  Eigen::Vector3d hwl = Eigen::Vector3d::Zero();  ///< height, width, length, metres
  /// Bottom centre of the 3D box in the camera frame (x right, y down, z forward), metres.
  Eigen::Vector3d location = Eigen::Vector3d::Zero();
  double ry = 0.0;
};

/// `frame track_id type truncated occluded alpha x1 y1 x2 y2 h w l x y z ry`, 17 columns.
/// Throws ParseError (source, 1-based line, reason) for a wrong column count or a non-number.
std::vector<KittiLabel> ReadKittiLabels(std::istream& in, const std::string& source);
std::vector<KittiLabel> ReadKittiLabels(const std::string& path);

/// The 3D box's centre in the world: T_world_camera(frame) * (location - (0, h / 2, 0)).
Eigen::Vector3d LabelCentreWorld(const KittiLabel& label, const Trajectory& T_world_camera);

/// Tracks of `type` that stay still in the world: every centre (LabelCentreWorld) within
/// max_deviation_m of the track's mean centre, and at least min_frames labels. Labels whose
/// frame has no pose are ignored.
std::set<int> StillTracks(const std::vector<KittiLabel>& labels, const Trajectory& T_world_camera,
                          const std::string& type, double max_deviation_m, int min_frames);

/// Pairwise association scores: over every pair of detections, "predicted" if the method puts
/// both on one landmark, "true" if both carry one track id. A detection the method leaves on
/// no landmark (-1) pairs with nothing.
struct PairwiseScores {
  double predicted_pairs = 0;
  double true_pairs = 0;
  double correct_pairs = 0;  ///< predicted and true
  double precision = 0.0;    ///< correct / predicted (1 when nothing is predicted)
  double recall = 0.0;       ///< correct / true (1 when nothing is true)
};
/// `landmark[i]` and `track[i]`: detection i's landmark (-1: none) and true track (>= 0).
PairwiseScores ScorePairs(const std::vector<int>& landmark, const std::vector<int>& track);

struct Stats {
  int count = 0;
  double median = 0.0;
  double mean = 0.0;
  double p90 = 0.0;  ///< 90th percentile (nearest rank)
  double max = 0.0;
};
Stats Summarise(std::vector<double> values);

/// A top-view SVG: the trajectory as a polyline and points coloured by class, on world axes
/// (axis_u, axis_v) (0 x, 1 y, 2 z; v drawn upwards unless flip_v), equal scale, with a legend.
/// The view is the trajectory's extent (the points' without one) grown by margin_m; points
/// beyond it are counted in the subtitle, not drawn.
struct TopViewPoint {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  int class_id = 0;
};
std::string TopViewSvg(const std::string& title, const std::vector<Eigen::Vector3d>& trajectory,
                       const std::vector<TopViewPoint>& points,
                       const std::map<int, std::string>& class_names, int axis_u, int axis_v,
                       bool flip_v, double margin_m, int width_px = 520);

/// Unpacks `archive` (.tar.gz) into `dir` (created) with tar; throws IoError when tar fails.
void ExtractTarGz(const std::string& archive, const std::string& dir);

}  // namespace rendezvous::bench::real
