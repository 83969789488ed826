#include "rendezvous/frontend/dataset_player.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::frontend {

namespace fs = std::filesystem;

std::string ToString(DatasetLayout layout) {
  switch (layout) {
    case DatasetLayout::kAuto:
      return "auto";
    case DatasetLayout::kKeyframes:
      return "keyframes";
    case DatasetLayout::kTum:
      return "tum";
  }
  return "auto";
}

DatasetLayout DatasetLayoutFromString(const std::string& text, const std::string& field) {
  if (text == "auto") return DatasetLayout::kAuto;
  if (text == "keyframes") return DatasetLayout::kKeyframes;
  if (text == "tum") return DatasetLayout::kTum;
  throw ConfigError(field, "unknown dataset layout '" + text + "' (auto, keyframes, tum)");
}

bool DatasetParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  std::string camera_why;
  if (!camera.IsValid(&camera_why)) return fail("camera." + camera_why);
  if (camera.HasDistortion())
    return fail("camera.d: distortion is not supported (rectified images only)");
  if (!(depth_units_per_m > 0 && std::isfinite(depth_units_per_m))) {
    return fail("depth_units_per_m must be > 0");
  }
  if (detection_class.empty()) return fail("detection_class must not be empty");
  if (!(min_detection_score >= 0 && min_detection_score <= 1)) {
    return fail("min_detection_score must be in [0, 1]");
  }
  if (!(max_association_dt_s > 0 && std::isfinite(max_association_dt_s))) {
    return fail("max_association_dt_s must be > 0");
  }
  return true;
}

namespace {

/// Calls `row(fields, line_number)` for every non-blank, non-comment line of a text file.
template <typename RowFn>
void ForEachRow(const std::string& path, RowFn row) {
  std::ifstream in(path);
  if (!in) throw IoError("cannot open " + path);
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    std::vector<std::string> tokens;
    for (std::string token; fields >> token;) tokens.push_back(token);
    row(tokens, line_number);
  }
}

double ParseNumber(const std::string& token, const std::string& path, int line, const char* what) {
  try {
    std::size_t used = 0;
    const double value = std::stod(token, &used);
    if (used == token.size() && std::isfinite(value)) return value;
  } catch (const std::exception&) {
  }
  throw ParseError(path, line, std::string(what) + " is not a finite number: '" + token + "'");
}

void RequireColumns(const std::vector<std::string>& tokens, std::size_t n, const std::string& path,
                    int line, const char* format) {
  if (tokens.size() != n) {
    throw ParseError(path, line,
                     "expected " + std::to_string(n) + " columns (" + format + "), got " +
                         std::to_string(tokens.size()));
  }
}

bool IsFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

/// 4-digit frame number of CubeSLAM names (`0012_rgb_raw.jpg`), or -1.
long FrameNumber(const std::string& name, const std::string& suffix) {
  if (name.size() <= suffix.size() ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) {
    return -1;
  }
  const std::string digits = name.substr(0, name.size() - suffix.size());
  if (digits.empty() || !std::all_of(digits.begin(), digits.end(), ::isdigit)) return -1;
  return std::stol(digits);
}

std::vector<Frame> ReadKeyframeLayout(const fs::path& dir, const DatasetParams& params) {
  const fs::path rgb_dir = dir / "raw_imgs";
  const fs::path depth_dir = dir / "depth_imgs";
  const fs::path detection_dir = dir / "filter_2d_obj_txts";
  const std::string rgb_suffix = "_rgb_raw.jpg";
  std::vector<std::pair<long, std::string>> rgb;  // (frame number, digits as written)
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(rgb_dir, ec)) {
    const std::string name = entry.path().filename().string();
    const long number = FrameNumber(name, rgb_suffix);
    if (number >= 0) rgb.emplace_back(number, name.substr(0, name.size() - rgb_suffix.size()));
  }
  if (ec) throw IoError("cannot list " + rgb_dir.string() + ": " + ec.message());
  if (rgb.empty()) throw IoError("no NNNN" + rgb_suffix + " images in " + rgb_dir.string());
  std::sort(rgb.begin(), rgb.end());

  std::vector<Frame> frames;
  for (const auto& [number, digits] : rgb) {
    Frame f;
    f.index = frames.size();
    f.stamp = static_cast<double>(f.index);
    f.rgb_path = (rgb_dir / (digits + rgb_suffix)).string();
    f.depth_path = (depth_dir / (digits + "_depth_raw.png")).string();
    if (!IsFile(f.depth_path)) throw IoError("missing depth image " + f.depth_path);
    const fs::path detections = detection_dir / (digits + "_yolo2_0.15.txt");
    if (IsFile(detections)) {
      f.has_detections_file = true;
      for (Detection& d : ReadDetections(detections.string(), params.detection_class)) {
        if (d.score >= params.min_detection_score) f.detections.push_back(std::move(d));
      }
    }
    frames.push_back(std::move(f));
  }

  const fs::path truth = dir / "truth_cam_poses.txt";
  if (IsFile(truth)) {
    const auto poses = ReadCameraPoses(truth.string());
    if (poses.size() != frames.size()) {
      throw ParseError(truth.string(), 0,
                       "expected one pose per frame (" + std::to_string(frames.size()) +
                           " frames), got " + std::to_string(poses.size()));
    }
    for (std::size_t i = 0; i < frames.size(); ++i) {
      frames[i].stamp = poses[i].stamp;
      frames[i].T_world_camera = poses[i].T_world_camera;
    }
  }
  return frames;
}

/// Index of the entry of `list` (sorted by stamp) nearest to `stamp` within max_dt, or -1.
long Nearest(const std::vector<double>& stamps, double stamp, double max_dt) {
  const auto it = std::lower_bound(stamps.begin(), stamps.end(), stamp);
  long best = -1;
  double best_dt = std::numeric_limits<double>::infinity();
  for (auto c : {it, it == stamps.begin() ? it : it - 1}) {
    if (c == stamps.end()) continue;
    const double dt = std::abs(*c - stamp);
    if (dt <= max_dt && dt < best_dt) {
      best = c - stamps.begin();
      best_dt = dt;
    }
  }
  return best;
}

std::vector<Frame> ReadTumLayout(const fs::path& dir, const DatasetParams& params) {
  auto rgb = ReadFileList((dir / "rgb.txt").string());
  auto depth = ReadFileList((dir / "depth.txt").string());
  auto by_stamp = [](const StampedFile& a, const StampedFile& b) { return a.stamp < b.stamp; };
  std::stable_sort(rgb.begin(), rgb.end(), by_stamp);
  std::stable_sort(depth.begin(), depth.end(), by_stamp);
  std::vector<double> depth_stamps;
  for (const auto& d : depth) depth_stamps.push_back(d.stamp);

  std::vector<StampedCameraPose> truth;
  std::vector<double> truth_stamps;
  if (IsFile(dir / "groundtruth.txt")) {
    truth = ReadCameraPoses((dir / "groundtruth.txt").string());
    std::stable_sort(truth.begin(), truth.end(),
                     [](const auto& a, const auto& b) { return a.stamp < b.stamp; });
    for (const auto& p : truth) truth_stamps.push_back(p.stamp);
  }

  // One frame per rgb image with a depth image within max dt (TUM's associate.py, greedy on
  // the rgb order; a depth image is used once).
  std::vector<bool> depth_used(depth.size(), false);
  std::vector<Frame> frames;
  for (const auto& r : rgb) {
    const long d = Nearest(depth_stamps, r.stamp, params.max_association_dt_s);
    if (d < 0 || depth_used[d]) continue;
    depth_used[d] = true;
    Frame f;
    f.index = frames.size();
    f.stamp = r.stamp;
    f.rgb_path = (dir / r.path).string();
    f.depth_path = (dir / depth[d].path).string();
    if (!IsFile(f.rgb_path)) {
      throw IoError((dir / "rgb.txt").string() + ":" + std::to_string(r.line) + ": missing image " +
                    f.rgb_path);
    }
    if (!IsFile(f.depth_path)) {
      throw IoError((dir / "depth.txt").string() + ":" + std::to_string(depth[d].line) +
                    ": missing depth image " + f.depth_path);
    }
    const long g = Nearest(truth_stamps, r.stamp, params.max_association_dt_s);
    if (g >= 0) f.T_world_camera = truth[g].T_world_camera;
    frames.push_back(std::move(f));
  }
  if (frames.empty()) {
    throw IoError("no rgb image of " + (dir / "rgb.txt").string() +
                  " has a depth image within max_association_dt_s");
  }
  return frames;
}

}  // namespace

std::vector<Detection> ReadDetections(const std::string& path, const std::string& class_name) {
  std::vector<Detection> out;
  ForEachRow(path, [&](const std::vector<std::string>& t, int line) {
    RequireColumns(t, 5, path, line, "x1 y1 w h score");
    const double x1 = ParseNumber(t[0], path, line, "x1");
    const double y1 = ParseNumber(t[1], path, line, "y1");
    const double w = ParseNumber(t[2], path, line, "w");
    const double h = ParseNumber(t[3], path, line, "h");
    const double score = ParseNumber(t[4], path, line, "score");
    if (!(w > 0 && h > 0)) throw ParseError(path, line, "box width and height must be > 0");
    if (!(score >= 0 && score <= 1)) throw ParseError(path, line, "score must be in [0, 1]");
    Detection d;
    d.class_name = class_name;
    d.box = {x1 - 1.0, y1 - 1.0, x1 - 1.0 + w, y1 - 1.0 + h};
    d.score = score;
    out.push_back(std::move(d));
  });
  return out;
}

std::vector<StampedCameraPose> ReadCameraPoses(const std::string& path) {
  std::vector<StampedCameraPose> out;
  ForEachRow(path, [&](const std::vector<std::string>& t, int line) {
    RequireColumns(t, 8, path, line, "stamp tx ty tz qx qy qz qw");
    double v[8];
    static const char* kNames[8] = {"stamp", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};
    for (int k = 0; k < 8; ++k) v[k] = ParseNumber(t[k], path, line, kNames[k]);
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (std::abs(1.0 - q.norm()) > 1e-3) {
      throw ParseError(path, line, "quaternion norm " + std::to_string(q.norm()) + " is not 1");
    }
    out.push_back({v[0], Pose3::FromQuaternion(q, Eigen::Vector3d(v[1], v[2], v[3]))});
  });
  return out;
}

std::vector<StampedFile> ReadFileList(const std::string& path) {
  std::vector<StampedFile> out;
  ForEachRow(path, [&](const std::vector<std::string>& t, int line) {
    RequireColumns(t, 2, path, line, "stamp path");
    out.push_back({ParseNumber(t[0], path, line, "stamp"), t[1], line});
  });
  return out;
}

DatasetPlayer DatasetPlayer::Open(const std::string& dir, const DatasetParams& params) {
  std::string why;
  if (!params.IsValid(&why)) throw ConfigError("dataset", why);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw IoError("missing dataset folder " + dir);
  DatasetPlayer player;
  player.dir_ = dir;
  player.params_ = params;
  player.layout_ = params.layout;
  if (player.layout_ == DatasetLayout::kAuto) {
    if (fs::is_directory(fs::path(dir) / "raw_imgs", ec)) {
      player.layout_ = DatasetLayout::kKeyframes;
    } else if (IsFile(fs::path(dir) / "rgb.txt")) {
      player.layout_ = DatasetLayout::kTum;
    } else {
      throw IoError("dataset folder " + dir + " has neither raw_imgs/ nor rgb.txt");
    }
  }
  player.frames_ = player.layout_ == DatasetLayout::kKeyframes ? ReadKeyframeLayout(dir, params)
                                                               : ReadTumLayout(dir, params);
  return player;
}

bool DatasetPlayer::HasGroundTruth() const {
  return !frames_.empty() && std::all_of(frames_.begin(), frames_.end(), [](const Frame& f) {
    return f.T_world_camera.has_value();
  });
}

GrayImage DatasetPlayer::LoadGray(std::size_t i) const { return LoadGrayImage(frame(i).rgb_path); }

DepthImage DatasetPlayer::LoadDepth(std::size_t i) const {
  return LoadDepthImage(frame(i).depth_path, params_.depth_units_per_m);
}

}  // namespace rendezvous::frontend
