// Plays RGB-D datasets from disk: frames (rgb, depth, optional ground truth, optional 2D
// detections) in time order, with the camera and depth scale from params.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "rendezvous/frontend/image.h"
#include "rendezvous/interfaces/pixel_box.h"
#include "rendezvous/interfaces/se3.h"

namespace rendezvous::frontend {

/// One 2D object detection of a frame.
struct Detection {
  std::string class_name;
  PixelBox box;
  double score = 0.0;  ///< detector confidence, [0, 1]
};

/// One RGB-D frame of a dataset.
struct Frame {
  std::size_t index = 0;  ///< position in the dataset, 0-based
  double stamp = 0.0;     ///< seconds (the frame index when the dataset has no stamps)
  std::string rgb_path;
  std::string depth_path;
  /// Ground truth T_world_camera (camera to world), when the dataset has it.
  std::optional<Pose3> T_world_camera;
  bool has_detections_file = false;  ///< a detections file exists (it may be empty)
  std::vector<Detection> detections;
};

enum class DatasetLayout {
  kAuto,       ///< kKeyframes when raw_imgs/ exists, else kTum when rgb.txt exists
  kKeyframes,  ///< CubeSLAM keyframes: raw_imgs/NNNN_rgb_raw.jpg, depth_imgs/NNNN_depth_raw.png,
               ///< filter_2d_obj_txts/NNNN_yolo2_0.15.txt, truth_cam_poses.txt (line k = frame k)
  kTum,        ///< TUM RGB-D: rgb.txt, depth.txt (`stamp path`), groundtruth.txt (TUM poses)
};
std::string ToString(DatasetLayout layout);
/// "auto", "keyframes" or "tum"; anything else throws ConfigError naming `field`.
DatasetLayout DatasetLayoutFromString(const std::string& text, const std::string& field);

struct DatasetParams {
  DatasetLayout layout = DatasetLayout::kAuto;
  /// Pinhole without distortion (the images are rectified); T_robot_camera is not used.
  CameraInfo camera = TumFreiburg3Camera();
  double depth_units_per_m = 5000;  ///< depth PNG value per metre (TUM 5000, Redwood 1000)
  /// Class given to the detections of the keyframe layout (its files carry no class; in
  /// fr3/cabinet every box is the cabinet).
  std::string detection_class = "cabinet";
  double min_detection_score = 0.0;  ///< weaker detections are dropped, [0, 1]
  /// TUM layout: max |dt| of an rgb-depth and an rgb-ground-truth pair (TUM associate.py uses
  /// 0.02 s), s.
  double max_association_dt_s = 0.02;

  bool IsValid(std::string* why) const;
};

/// Reads a dataset folder once (file lists, poses, detections; images are loaded on demand).
class DatasetPlayer {
 public:
  /// Throws ConfigError for invalid params, IoError naming the path for a missing folder, list
  /// or image file (TUM layout: `rgb.txt:LINE: missing image PATH`), ParseError naming file and
  /// line for a malformed (truncated, non-finite) list, pose or detection line.
  static DatasetPlayer Open(const std::string& dir, const DatasetParams& params = {});

  std::size_t size() const { return frames_.size(); }
  const Frame& frame(std::size_t i) const { return frames_.at(i); }
  const std::vector<Frame>& frames() const { return frames_; }
  const DatasetParams& params() const { return params_; }
  const std::string& dir() const { return dir_; }
  DatasetLayout layout() const { return layout_; }
  /// True when every frame has a ground-truth pose.
  bool HasGroundTruth() const;

  /// Images of frame i; throw IoError naming the file.
  GrayImage LoadGray(std::size_t i) const;
  DepthImage LoadDepth(std::size_t i) const;

 private:
  DatasetPlayer() = default;
  std::string dir_;
  DatasetParams params_;
  DatasetLayout layout_ = DatasetLayout::kAuto;
  std::vector<Frame> frames_;
};

// The file parsers, exposed for tests. Blank lines and lines starting with '#' are skipped.

/// One box per line, `x1 y1 w h score`, 1-based pixels (YOLO boxes of CubeSLAM's
/// filter_2d_obj_txts); u_min = x1 - 1. Throws ParseError(path, line, reason) for a wrong
/// column count, a non-number, a non-positive size or a score outside [0, 1].
std::vector<Detection> ReadDetections(const std::string& path, const std::string& class_name);
/// `stamp tx ty tz qx qy qz qw` per line (T_world_camera); |1 - |q|| > 1e-3 is rejected.
struct StampedCameraPose {
  double stamp = 0.0;
  Pose3 T_world_camera;
};
std::vector<StampedCameraPose> ReadCameraPoses(const std::string& path);
/// TUM rgb.txt / depth.txt: `stamp relative/path` per line.
struct StampedFile {
  double stamp = 0.0;
  std::string path;  ///< as written in the list (relative to the dataset folder)
  int line = 0;      ///< line of the list it was read from (1-based)
};
std::vector<StampedFile> ReadFileList(const std::string& path);

}  // namespace rendezvous::frontend
