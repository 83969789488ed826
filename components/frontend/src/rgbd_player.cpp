// Plays one robot's share of an RGB-D dataset through the visual odometry (see rgbd_player.h).
#include "rendezvous/frontend/rgbd_player.h"

#include <cmath>
#include <filesystem>
#include <limits>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::frontend {

namespace fs = std::filesystem;

CameraInfo ReadCameraFile(const std::string& path) {
  if (!fs::is_regular_file(path)) throw IoError("cannot open camera file " + path);
  const ParamNode n = ParamNode::LoadFile(path);
  n.RequireOnlyKeys({"image_width", "image_height", "camera_name", "camera_matrix",
                     "distortion_model", "distortion_coefficients", "rectification_matrix",
                     "projection_matrix"});
  auto matrix = [&](const char* name, size_t rows, size_t cols, bool required) {
    if (!n.Has(name)) {
      if (required) throw ConfigError(n.Where(name), "missing (rows, cols, data)");
      return std::vector<double>();
    }
    const ParamNode m = n.Section(name);
    m.RequireOnlyKeys({"rows", "cols", "data"});
    const long r = m.RequireInt("rows"), c = m.RequireInt("cols");
    std::vector<double> data = m.GetDoubleList("data", {});
    if (rows > 0 && (r != static_cast<long>(rows) || c != static_cast<long>(cols))) {
      throw ConfigError(m.Where("rows"),
                        "must be " + std::to_string(rows) + " x " + std::to_string(cols));
    }
    if (r < 0 || c < 0 || data.size() != static_cast<size_t>(r * c)) {
      throw ConfigError(m.Where("data"), "has " + std::to_string(data.size()) +
                                             " numbers, rows x cols = " + std::to_string(r * c));
    }
    return data;
  };
  const long width = n.RequireInt("image_width"), height = n.RequireInt("image_height");
  auto side = [&](long v, const char* name) {
    if (v < 1 || v > static_cast<long>(CameraInfo::kMaxImageSide))
      throw ConfigError(n.Where(name),
                        "must be in [1, " + std::to_string(CameraInfo::kMaxImageSide) + "]");
    return static_cast<uint32_t>(v);
  };
  const std::vector<double> K = matrix("camera_matrix", 3, 3, true);
  if (K[1] != 0.0 || K[3] != 0.0 || K[6] != 0.0 || K[7] != 0.0 || K[8] != 1.0) {
    throw ConfigError(n.Where("camera_matrix"),
                      "must be [fx 0 cx; 0 fy cy; 0 0 1] (no skew), row-major");
  }
  CameraInfo camera = CameraInfo::Pinhole(side(width, "image_width"), side(height, "image_height"),
                                          K[0], K[4], K[2], K[5]);
  camera.frame_id = n.GetString("camera_name", "");
  const std::vector<double> d = matrix("distortion_coefficients", 0, 0, false);
  camera.distortion_model = n.GetString("distortion_model", d.empty() ? "" : "plumb_bob");
  camera.d = d;
  if (camera.d.empty() && camera.distortion_model == "plumb_bob") camera.d.assign(5, 0.0);
  std::string why;
  if (!camera.IsValid(&why)) throw ConfigError(n.Where(), "camera: " + why);
  if (camera.HasDistortion()) {
    throw ConfigError(n.Where("distortion_coefficients"),
                      "non-zero distortion: the player needs rectified images");
  }
  return camera;
}

bool RgbdPlayerParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (dataset.empty()) return fail("dataset: required (a folder in the TUM or keyframe layout)");
  if (!(depth_units_per_m > 0 && std::isfinite(depth_units_per_m)))
    return fail("depth_units_per_m: must be > 0");
  if (detection_class.empty()) return fail("detection_class: must not be empty");
  if (!(min_detection_score >= 0 && min_detection_score <= 1))
    return fail("min_detection_score: must be in [0, 1]");
  if (first_frame < 0) return fail("first_frame: must be >= 0");
  if (last_frame < -1) return fail("last_frame: must be >= 0, or -1 for the last frame");
  if (last_frame >= 0 && last_frame < first_frame)
    return fail("last_frame: must be >= first_frame");
  if (!(frame_period_s >= 0 && std::isfinite(frame_period_s)))
    return fail("frame_period_s: must be >= 0 (0: the dataset's stamps)");
  if (!(start_s >= 0 && std::isfinite(start_s))) return fail("start_s: must be >= 0");
  if (cloud_stride < 1) return fail("cloud_stride: must be >= 1");
  if (!(max_depth_m > 0.2 && std::isfinite(max_depth_m))) return fail("max_depth_m: must be > 0.2");
  if (expect_readers < 0) return fail("expect_readers: must be >= 0");
  if (!vo.IsValid(why)) return false;
  return box.IsValid(why);
}

RgbdPlayerParams RgbdPlayerParams::FromParams(const ParamNode& n) {
  n.RequireOnlyKeys({"dataset", "layout", "camera", "depth_units_per_m", "detection_class",
                     "min_detection_score", "first_frame", "last_frame", "frame_period_s",
                     "start_s", "cloud_stride", "max_depth_m", "expect_readers"});
  RgbdPlayerParams p;
  p.dataset = n.GetString("dataset", p.dataset);
  p.layout = DatasetLayoutFromString(n.GetString("layout", ToString(p.layout)), n.Where("layout"));
  p.camera_file = n.GetString("camera", p.camera_file);
  p.depth_units_per_m = n.GetDouble("depth_units_per_m", p.depth_units_per_m);
  p.detection_class = n.GetString("detection_class", p.detection_class);
  p.min_detection_score = n.GetDouble("min_detection_score", p.min_detection_score);
  p.first_frame = n.GetInt("first_frame", p.first_frame);
  p.last_frame = n.GetInt("last_frame", p.last_frame);
  p.frame_period_s = n.GetDouble("frame_period_s", p.frame_period_s);
  p.start_s = n.GetDouble("start_s", p.start_s);
  p.cloud_stride = static_cast<int>(n.GetInt("cloud_stride", p.cloud_stride));
  p.max_depth_m = n.GetDouble("max_depth_m", p.max_depth_m);
  p.expect_readers = static_cast<int>(n.GetInt("expect_readers", p.expect_readers));
  std::string why;
  if (!p.IsValid(&why)) {
    const std::string field = why.substr(0, why.find(':'));
    throw ConfigError(n.Where(n.Has(field) ? field : ""), why);
  }
  return p;
}

struct RgbdPlayer::Impl {
  RgbdPlayerParams params;
  DatasetPlayer dataset;
  std::size_t first = 0, count = 0, played = 0;
  VisualOdometry vo;
  Pose3 T_odom_previous;

  Impl(const RgbdPlayerParams& p, DatasetPlayer d, std::size_t f, std::size_t n)
      : params(p), dataset(std::move(d)), first(f), count(n), vo(p.vo, dataset.params().camera) {}
};

namespace {

DatasetPlayer OpenDataset(const RgbdPlayerParams& p) {
  std::string why;
  if (!p.IsValid(&why)) throw ConfigError("rgbd_player." + why.substr(0, why.find(':')), why);
  DatasetParams dp;
  dp.layout = p.layout;
  dp.depth_units_per_m = p.depth_units_per_m;
  dp.detection_class = p.detection_class;
  dp.min_detection_score = p.min_detection_score;
  std::string camera_file = p.camera_file;
  if (camera_file.empty() && fs::is_regular_file(fs::path(p.dataset) / "camera.yaml"))
    camera_file = (fs::path(p.dataset) / "camera.yaml").string();
  if (!camera_file.empty()) dp.camera = ReadCameraFile(camera_file);
  return DatasetPlayer::Open(p.dataset, dp);
}

}  // namespace

RgbdPlayer::RgbdPlayer(const RgbdPlayerParams& params) {
  DatasetPlayer d = OpenDataset(params);
  const auto n = static_cast<long>(d.size());
  if (params.first_frame >= n) {
    throw ConfigError("rgbd_player.first_frame", "frame " + std::to_string(params.first_frame) +
                                                     " is beyond the dataset's " +
                                                     std::to_string(n) + " frames");
  }
  if (params.last_frame >= n) {
    throw ConfigError("rgbd_player.last_frame", "frame " + std::to_string(params.last_frame) +
                                                    " is beyond the dataset's " +
                                                    std::to_string(n) + " frames");
  }
  const long last = params.last_frame < 0 ? n - 1 : params.last_frame;
  impl_ = std::make_unique<Impl>(params, std::move(d), static_cast<std::size_t>(params.first_frame),
                                 static_cast<std::size_t>(last - params.first_frame + 1));
}

RgbdPlayer::~RgbdPlayer() = default;
RgbdPlayer::RgbdPlayer(RgbdPlayer&&) noexcept = default;
RgbdPlayer& RgbdPlayer::operator=(RgbdPlayer&&) noexcept = default;

std::size_t RgbdPlayer::size() const { return impl_->count; }
std::size_t RgbdPlayer::next() const { return impl_->played; }
const CameraInfo& RgbdPlayer::camera() const { return impl_->dataset.params().camera; }
const DatasetPlayer& RgbdPlayer::dataset() const { return impl_->dataset; }

double RgbdPlayer::StampOf(std::size_t k) const {
  const RgbdPlayerParams& p = impl_->params;
  if (p.frame_period_s > 0) return p.start_s + p.frame_period_s * static_cast<double>(k);
  const double t0 = impl_->dataset.frame(impl_->first).stamp;
  return p.start_s + std::max(0.0, impl_->dataset.frame(impl_->first + k).stamp - t0);
}

PlayedKeyframe RgbdPlayer::Next() {
  Impl& m = *impl_;
  if (m.played >= m.count) throw ProblemError("RgbdPlayer::Next: every keyframe was played");
  PlayedKeyframe out;
  out.index = m.played;
  out.frame = m.first + m.played;
  out.stamp_s = StampOf(m.played);
  const Frame& f = m.dataset.frame(out.frame);
  const GrayImage gray = m.dataset.LoadGray(out.frame);
  const DepthImage depth = m.dataset.LoadDepth(out.frame);
  const FrameResult r = m.vo.Track(gray, depth, f.stamp);
  out.status = r.status;
  out.T_odom_camera = r.T_world_this;
  out.T_previous_this = m.played == 0 ? Pose3() : m.T_odom_previous.Inverse() * r.T_world_this;
  // VO measures against its reference keyframe; the information of that measurement stands in
  // for the motion since the previous keyframe (the same when every frame is a keyframe).
  out.information = m.played == 0 ? Matrix6::Identity() : r.information;
  m.T_odom_previous = r.T_world_this;

  const CameraInfo& K = camera();
  const int s = m.params.cloud_stride;
  out.cloud_width = static_cast<uint32_t>((depth.width + s - 1) / s);
  out.cloud_height = static_cast<uint32_t>((depth.height + s - 1) / s);
  out.cloud.reserve(static_cast<size_t>(out.cloud_width) * out.cloud_height);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < depth.height; v += s) {
    for (int u = 0; u < depth.width; u += s) {
      const float z = depth.at(u, v);
      if (std::isfinite(z) && z > 0.2f && z < m.params.max_depth_m) {
        out.cloud.push_back(K.Backproject(u, v, z).cast<float>());
      } else {
        out.cloud.emplace_back(nan, nan, nan);
      }
    }
  }
  out.has_detections_file = f.has_detections_file;
  out.detections = f.detections;
  for (const Detection& d : out.detections) {
    const std::optional<BoxPoints> b = ObserveObject(depth, K, d, m.params.box);
    out.centroids.push_back(b ? b->centroid_camera : Eigen::Vector3d::Zero());
    out.centroid_points.push_back(b ? b->num_points : 0);
  }
  ++m.played;
  return out;
}

}  // namespace rendezvous::frontend
