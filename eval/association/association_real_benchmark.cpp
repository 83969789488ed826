// Probabilistic data association for semantic SLAM (Bowman et al., "Probabilistic data
// association for semantic SLAM", ICRA 2017; association::SemanticSlam) on real detections,
// EM against the hard (maximum likelihood, Hungarian) baseline:
//  --tum: YOLO boxes of TUM fr3_long_office_household, poses from the ground truth, odometry
//    from consecutive ground-truth poses with seeded noise; landmarks per class, the boxes'
//    reprojection error at the ground-truth poses, a top view in report.html.
//  --kitti SEQ: KITTI tracking boxes of parked cars with their depth, ORB-SLAM3 poses;
//    pairwise association precision and recall against the track ids.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bench_common.h"
#include "real_data.h"
#include "rendezvous/association/e_step.h"
#include "rendezvous/association/measurement.h"
#include "rendezvous/association/semantic_slam.h"
#include "rendezvous/interfaces/camera_info.h"
#include "rendezvous/interfaces/command_line.h"
#include "rendezvous/interfaces/data_root.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/interfaces/trajectory_io.h"

namespace rendezvous::bench {
namespace {

using namespace rendezvous::bench::real;  // NOLINT: this file is the benchmark of real_data.h
namespace assoc = rendezvous::association;
namespace fs = std::filesystem;
constexpr const char* kProgram = "rendezvous_bench_association_real";
constexpr const char* kTumDir = "detections/tum_fr3_long_office";
constexpr const char* kKittiDir = "detections/kitti_tracking";

struct Options {
  bool tum = false;
  std::vector<std::string> kitti;  ///< sequences
  bool quick = false;
  int tum_every = 5;         ///< TUM: every N-th RGB frame is a keyframe
  int tum_max_frames = 0;    ///< TUM: RGB frames read, 0: all
  int kitti_every = 1;       ///< KITTI: every N-th frame is a keyframe
  int kitti_max_frames = 0;  ///< KITTI: frames read, 0: all
  int solve_every = 10;      ///< Solve(window) after every N keyframes
  int window = 10;           ///< keyframes of the windowed E step
  double sigma_t_m = 0.01;   ///< odometry sigma per keyframe, metres per axis
  double sigma_r_rad = 0.005;
  uint32_t seed = 1;
  double class_correct = 0.9;
  double default_depth_m = 2.0;
  /// TUM: SemanticSlamParams::box_sigma_fraction. YOLO boxes jitter far more than the 0.1 that
  /// fits KITTI's labelled boxes (which keep the default).
  double box_sigma_fraction = 0.25;
  double border_px = 0.0;  ///< TUM: boxes this close to the image border are dropped, 0 keeps all
  double parked_deviation_m = 1.0;
  int min_detections = 3;  ///< landmarks counted in the map: at least this many detections
  std::string out = "association_real_out";
  std::string json_path;
};

std::optional<int> ParseArgs(int argc, char** argv, Options* o) {
  CLI::App app("", kProgram);
  cli::Describe(
      &app, std::string(kProgram) + " [--tum] [--kitti SEQ]... [--quick] [--out DIR] [--json OUT]",
      "EM against hard association (Bowman et al. ICRA 2017) on real detections:\n"
      "--tum: YOLO boxes of TUM fr3_long_office_household at ground-truth poses (odometry =\n"
      "  consecutive ground-truth poses with seeded noise); landmarks per class, reprojection\n"
      "  error of the boxes' centres, a top view in DIR/report.html.\n"
      "--kitti SEQ (0000, 0003, 0004): KITTI tracking boxes of parked cars with depth, ORB-SLAM3\n"
      "  poses; pairwise association precision/recall against the track ids.\n"
      "Data from $RENDEZVOUS_DATA (" +
          std::string(kTumDir) + ", " + kKittiDir + ").",
      "Tables go to stdout, progress to stderr. Exits 0 after printing the numbers (no "
      "thresholds), 77 when the data is missing (1 under CI=true), 1 on an error, 2 on a usage "
      "error.");
  app.add_flag("--tum", o->tum, "run TUM fr3_long_office_household");
  app.add_option("--kitti", o->kitti, "run this KITTI tracking sequence (repeatable)")
      ->option_text("SEQ")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->check(CLI::IsMember({"0000", "0003", "0004"}));
  app.add_option("--tum-every", o->tum_every, "TUM: every N-th RGB frame (default 5)")
      ->option_text("N")
      ->check(CLI::Range(1, 1000));
  app.add_option("--tum-max-frames", o->tum_max_frames, "TUM: first N RGB frames, 0 all")
      ->option_text("N")
      ->check(CLI::Range(0, 1000000));
  app.add_option("--kitti-every", o->kitti_every, "KITTI: every N-th frame (default 1)")
      ->option_text("N")
      ->check(CLI::Range(1, 1000));
  app.add_option("--kitti-max-frames", o->kitti_max_frames, "KITTI: first N frames, 0 all")
      ->option_text("N")
      ->check(CLI::Range(0, 1000000));
  app.add_option("--solve-every", o->solve_every, "Solve(window) every N keyframes (default 10)")
      ->option_text("N")
      ->check(CLI::Range(1, 100000));
  app.add_option("--window", o->window, "keyframes of the windowed E step (default 10)")
      ->option_text("N")
      ->check(CLI::Range(0, 100000));
  app.add_option("--odometry-sigma-t", o->sigma_t_m,
                 "odometry sigma per keyframe and axis, metres (default 0.01)")
      ->option_text("M")
      ->check(cli::kFinite & CLI::PositiveNumber);
  app.add_option("--odometry-sigma-r", o->sigma_r_rad,
                 "odometry sigma per keyframe and axis, radians (default 0.005)")
      ->option_text("RAD")
      ->check(cli::kFinite & CLI::PositiveNumber);
  app.add_option("--seed", o->seed, "seed of the TUM odometry noise (default 1)")->option_text("S");
  app.add_option("--class-correct", o->class_correct,
                 "TUM: detector model p(detected = true class) (default 0.9)")
      ->option_text("P")
      ->check(CLI::Range(0.01, 1.0));
  app.add_option("--default-depth", o->default_depth_m,
                 "TUM: depth of a new landmark on its ray, metres (default 2)")
      ->option_text("M")
      ->check(cli::kFinite & CLI::PositiveNumber);
  app.add_option("--tum-box-sigma-fraction", o->box_sigma_fraction,
                 "TUM: sigma of a box centre as a fraction of the box's size (default 0.25)")
      ->option_text("F")
      ->check(cli::kFinite & CLI::PositiveNumber);
  app.add_option("--border", o->border_px,
                 "TUM: drop boxes within this of the image border (truncated: their centre is "
                 "not the object's), pixels; 0 keeps all (default 0)")
      ->option_text("PX")
      ->check(cli::kFinite & CLI::NonNegativeNumber);
  app.add_option("--parked-deviation", o->parked_deviation_m,
                 "KITTI: a Car track is parked when every world centre is within this of its "
                 "mean, metres (default 1)")
      ->option_text("M")
      ->check(cli::kFinite & CLI::PositiveNumber);
  app.add_option("--min-detections", o->min_detections,
                 "landmarks in the map: at least N most-likely detections (default 3)")
      ->option_text("N")
      ->check(CLI::Range(1, 100000));
  app.add_flag(
      "--quick", o->quick,
      "smoke test: TUM first 600 frames every 10th (KITTI is left whole: 0000's parked cars "
      "appear from frame 109 on, and it runs in a second)");
  app.add_option("--out", o->out, "folder of report.html (default association_real_out)")
      ->option_text("DIR");
  app.add_option("--json", o->json_path,
                 "write the results to this JSON file (default DIR/results.json)")
      ->option_text("OUT.json");
  if (const auto code = cli::Parse(app, argc, argv)) return code;
  if (!o->tum && o->kitti.empty()) {
    std::fprintf(stderr, "%s: give --tum and/or --kitti SEQ (see --help)\n", kProgram);
    return 2;
  }
  if (o->quick) {
    o->tum_every = std::max(o->tum_every, 10);
    o->tum_max_frames = o->tum_max_frames > 0 ? std::min(o->tum_max_frames, 600) : 600;
  }
  if (o->json_path.empty()) o->json_path = o->out + "/results.json";
  return std::nullopt;
}

Matrix6 OdometryInformation(const Options& o) {
  Matrix6 info = Matrix6::Zero();
  info.diagonal().head<3>().setConstant(1.0 / (o.sigma_t_m * o.sigma_t_m));
  info.diagonal().tail<3>().setConstant(1.0 / (o.sigma_r_rad * o.sigma_r_rad));
  return info;
}

Json StatsJson(const Stats& s) {
  Json j = Json::object();
  j["count"] = s.count;
  j["median"] = s.median;
  j["mean"] = s.mean;
  j["p90"] = s.p90;
  j["max"] = s.max;
  return j;
}

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<') {
      out += "&lt;";
    } else if (c == '>') {
      out += "&gt;";
    } else if (c == '&') {
      out += "&amp;";
    } else {
      out += c;
    }
  }
  return out;
}

// ---- TUM ----

struct TumFrame {
  std::string stamp_text;  // the file name of its YOLO boxes, without ".txt"
  double stamp = 0.0;
  Pose3 T_world_camera;  // ground truth, nearest stamp
};

std::vector<TumFrame> ReadTumFrames(const std::string& dir, const Options& o) {
  const Trajectory gt = ReadTum(dir + "/groundtruth.txt");
  if (gt.empty()) throw IoError(dir + "/groundtruth.txt: no poses");
  std::ifstream in(dir + "/rgb_full_demo.txt");
  if (!in) throw IoError(dir + "/rgb_full_demo.txt: cannot open");
  std::vector<TumFrame> frames;
  std::string line;
  int read = 0;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    TumFrame f;
    s >> f.stamp_text;
    try {
      f.stamp = std::stod(f.stamp_text);
    } catch (const std::exception&) {
      throw ParseError(dir + "/rgb_full_demo.txt", n, "stamp '" + f.stamp_text + "'");
    }
    const int index = read++;
    if (o.tum_max_frames > 0 && index >= o.tum_max_frames) break;
    if (index % o.tum_every != 0) continue;
    // Nearest ground-truth stamp (the ground truth is sorted, 100 Hz), within 20 ms.
    const auto it = std::lower_bound(gt.begin(), gt.end(), f.stamp,
                                     [](const StampedPose& p, double t) { return p.stamp < t; });
    const StampedPose* best = nullptr;
    for (auto c : {it, it == gt.begin() ? it : it - 1}) {
      if (c == gt.end()) continue;
      if (best == nullptr || std::abs(c->stamp - f.stamp) < std::abs(best->stamp - f.stamp)) {
        best = &*c;
      }
    }
    if (best == nullptr || std::abs(best->stamp - f.stamp) > 0.02) continue;
    f.T_world_camera = best->pose;
    frames.push_back(f);
  }
  return frames;
}

struct TumMethodResult {
  SolveStats stats;
  Stats reprojection_px;                   // at the ground-truth poses
  Stats reprojection_estimated_px;         // at the estimated poses (the map's own consistency)
  std::map<int, int> landmarks_per_class;  // landmarks with >= min_detections
  int landmarks_total = 0;
  int associated = 0;
  int clutter = 0;
  int behind_camera = 0;    // associated, but the landmark is behind the ground-truth camera
  double ate_rmse_m = 0.0;  // estimated keyframe poses against the ground truth, no alignment
  std::string svg;
};

Json RunTum(const Options& o, std::string* html) {
  const std::string dir = DataPath(kTumDir);
  std::vector<std::string> names;
  {
    std::ifstream in(dir + "/coco80_class_names.txt");
    if (!in) throw IoError(dir + "/coco80_class_names.txt: cannot open");
    for (std::string line; std::getline(in, line);) names.push_back(line);
  }
  const int num_classes = static_cast<int>(names.size());
  const std::string yolo_dir = o.out + "/tum_yolo";
  std::fprintf(stderr, "[tum] extracting yolo_txts.tar.gz into %s\n", yolo_dir.c_str());
  ExtractTarGz(dir + "/yolo_txts.tar.gz", yolo_dir);
  const std::vector<TumFrame> frames = ReadTumFrames(dir, o);
  if (frames.size() < 2) throw IoError(dir + ": fewer than 2 frames with ground truth");

  // Odometry: consecutive ground-truth poses, perturbed on the right by Exp(n), n ~ N(0,
  // diag(sigma_t^2 I3, sigma_r^2 I3)), seeded.
  std::mt19937 rng(o.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<KeyframeInput> keyframes(frames.size());
  int detections = 0, dropped = 0;
  for (size_t k = 0; k < frames.size(); ++k) {
    const std::string path = yolo_dir + "/yolo_txts/" + frames[k].stamp_text + ".txt";
    std::ifstream in(path);
    if (!in) throw IoError(path + ": cannot open");
    keyframes[k].detections = ReadYoloBoxes(in, path, num_classes);
    if (o.border_px > 0) {
      auto& d = keyframes[k].detections;
      const auto truncated = [&](const assoc::Detection& b) {
        const Eigen::Vector2d lo = b.z - (b.box_size_px.array() - 1).matrix() / 2;
        const Eigen::Vector2d hi = b.z + (b.box_size_px.array() - 1).matrix() / 2;
        return lo.x() < o.border_px || lo.y() < o.border_px || hi.x() > 639 - o.border_px ||
               hi.y() > 479 - o.border_px;
      };
      dropped += static_cast<int>(std::count_if(d.begin(), d.end(), truncated));
      d.erase(std::remove_if(d.begin(), d.end(), truncated), d.end());
    }
    detections += static_cast<int>(keyframes[k].detections.size());
    keyframes[k].information = OdometryInformation(o);
    if (k == 0) continue;
    Vector6 n;
    for (int i = 0; i < 6; ++i) n[i] = gauss(rng) * (i < 3 ? o.sigma_t_m : o.sigma_r_rad);
    keyframes[k].T_prev_this =
        frames[k - 1].T_world_camera.Inverse() * frames[k].T_world_camera * se3::Exp(n);
  }
  // The odometry alone, chained from the first ground-truth pose: the drift SemanticSlam starts
  // from.
  double odometry_se = 0;
  {
    Pose3 T = frames.front().T_world_camera;
    for (size_t k = 1; k < frames.size(); ++k) {
      T = T * keyframes[k].T_prev_this;
      odometry_se += (T.t - frames[k].T_world_camera.t).squaredNorm();
    }
  }
  const double odometry_ate_m = std::sqrt(odometry_se / static_cast<double>(frames.size()));
  std::fprintf(stderr,
               "[tum] %zu keyframes (every %d-th frame), %d detections (%d dropped at the "
               "border)\n",
               frames.size(), o.tum_every, detections, dropped);

  const CameraInfo camera = CameraInfo::Pinhole(640, 480, 535.4, 539.2, 320.1, 247.6);
  const assoc::DetectorModel model = assoc::DetectorModel::Uniform(num_classes, o.class_correct);
  std::vector<Eigen::Vector3d> gt_path;
  for (const auto& f : frames) gt_path.push_back(f.T_world_camera.t);
  std::map<int, TumMethodResult> results;  // by method
  for (assoc::Method method : {assoc::Method::kEm, assoc::Method::kHard}) {
    assoc::SemanticSlamParams params;
    params.method = method;
    params.default_depth_m = o.default_depth_m;
    params.box_sigma_fraction = o.box_sigma_fraction;
    TumMethodResult res;
    const assoc::SemanticSlamResults r =
        RunKeyframes(camera, model, params, frames.front().T_world_camera, keyframes, o.solve_every,
                     static_cast<size_t>(o.window), "tum", 50, &res.stats);
    std::vector<double> errors, errors_estimated;
    for (size_t k = 0; k < frames.size(); ++k) {
      for (size_t i = 0; i < keyframes[k].detections.size(); ++i) {
        const int j = r.most_likely[k][i];
        if (j < 0) {
          ++res.clutter;
          continue;
        }
        ++res.associated;
        const assoc::Prediction p =
            assoc::PredictBox(camera, frames[k].T_world_camera, r.landmarks[j].position);
        if (p.valid) {
          errors.push_back((keyframes[k].detections[i].z - p.h).norm());
        } else {
          ++res.behind_camera;
        }
        const assoc::Prediction q = assoc::PredictBox(camera, r.poses[k], r.landmarks[j].position);
        if (q.valid) errors_estimated.push_back((keyframes[k].detections[i].z - q.h).norm());
      }
    }
    res.reprojection_px = Summarise(errors);
    res.reprojection_estimated_px = Summarise(errors_estimated);
    double se = 0;
    for (size_t k = 0; k < frames.size(); ++k) {
      se += (r.poses[k].t - frames[k].T_world_camera.t).squaredNorm();
    }
    res.ate_rmse_m = std::sqrt(se / static_cast<double>(frames.size()));
    std::vector<TopViewPoint> points;
    std::map<int, std::string> legend;
    for (const auto& l : r.landmarks) {
      if (l.detections < o.min_detections) continue;
      ++res.landmarks_per_class[l.class_id];
      ++res.landmarks_total;
      points.push_back({l.position, l.class_id});
      legend[l.class_id] = names[l.class_id];
    }
    res.svg =
        TopViewSvg("TUM fr3_long_office_household, " + assoc::ToString(method) +
                       ": landmarks with >= " + std::to_string(o.min_detections) + " detections",
                   gt_path, points, legend, 0, 1, false, 3.0);
    results[static_cast<int>(method)] = res;
  }

  const TumMethodResult& em = results[static_cast<int>(assoc::Method::kEm)];
  const TumMethodResult& hard = results[static_cast<int>(assoc::Method::kHard)];
  std::printf(
      "TUM fr3_long_office_household: %zu keyframes (every %d-th RGB frame), %d YOLO boxes, "
      "odometry = ground truth x Exp(N(0, %g m, %g rad)), seed %u,\ndetector model class "
      "correct %g over %d COCO classes, default depth %g m. Reprojection: box centre against "
      "its landmark projected at the ground-truth pose.\n\n",
      frames.size(), o.tum_every, detections, o.sigma_t_m, o.sigma_r_rad, o.seed, o.class_correct,
      num_classes, o.default_depth_m);
  std::printf("%-28s %12s %12s\n", "", "em", "hard");
  const auto row = [](const char* name, double a, double b) {
    std::printf("%-28s %12.2f %12.2f\n", name, a, b);
  };
  row("landmarks (>= min det)", em.landmarks_total, hard.landmarks_total);
  row("associated detections", em.associated, hard.associated);
  row("clutter detections", em.clutter, hard.clutter);
  row("landmark behind gt camera", em.behind_camera, hard.behind_camera);
  row("reproj median px", em.reprojection_px.median, hard.reprojection_px.median);
  row("reproj mean px", em.reprojection_px.mean, hard.reprojection_px.mean);
  row("reproj p90 px", em.reprojection_px.p90, hard.reprojection_px.p90);
  row("  at est. poses: median px", em.reprojection_estimated_px.median,
      hard.reprojection_estimated_px.median);
  row("  at est. poses: p90 px", em.reprojection_estimated_px.p90,
      hard.reprojection_estimated_px.p90);
  row("keyframe ATE m (no align)", em.ate_rmse_m, hard.ate_rmse_m);
  row("  odometry alone ATE m", odometry_ate_m, odometry_ate_m);
  row("seconds", em.stats.seconds, hard.stats.seconds);
  row("em iterations (last)", em.stats.em_iterations, hard.stats.em_iterations);
  std::printf("\nLandmarks per class (>= %d detections):\n%-16s %6s %6s\n", o.min_detections,
              "class", "em", "hard");
  std::set<int> classes;
  for (const auto& [c, n] : em.landmarks_per_class) classes.insert(c);
  for (const auto& [c, n] : hard.landmarks_per_class) classes.insert(c);
  const auto count = [](const TumMethodResult& r, int c) {
    const auto it = r.landmarks_per_class.find(c);
    return it == r.landmarks_per_class.end() ? 0 : it->second;
  };
  for (int c : classes) {
    std::printf("%-16s %6d %6d\n", names[c].c_str(), count(em, c), count(hard, c));
  }
  std::printf("\n");

  Json j = Json::object();
  j["keyframes"] = frames.size();
  j["frame_every"] = o.tum_every;
  j["max_frames"] = o.tum_max_frames;
  j["detections"] = detections;
  j["border_px"] = o.border_px;
  j["dropped_at_border"] = dropped;
  j["box_sigma_fraction"] = o.box_sigma_fraction;
  j["odometry_sigma_t_m"] = o.sigma_t_m;
  j["odometry_sigma_r_rad"] = o.sigma_r_rad;
  j["seed"] = o.seed;
  j["class_correct"] = o.class_correct;
  j["num_classes"] = num_classes;
  j["default_depth_m"] = o.default_depth_m;
  j["odometry_only_ate_rmse_m"] = odometry_ate_m;
  j["min_detections"] = o.min_detections;
  j["solve_every"] = o.solve_every;
  j["window"] = o.window;
  std::ostringstream table;
  table << "<table border='1' cellpadding='3'><tr><th>class</th><th>em</th><th>hard</th></tr>";
  for (int c : classes) {
    table << "<tr><td>" << Escape(names[c]) << "</td><td>" << count(em, c) << "</td><td>"
          << count(hard, c) << "</td></tr>";
  }
  table << "</table>";
  std::ostringstream summary;
  summary << std::fixed << std::setprecision(3)
          << "<table border='1' cellpadding='3'><tr><th></th><th>em</th><th>hard</th></tr>";
  const auto hrow = [&](const char* name, double a, double b) {
    summary << "<tr><td>" << name << "</td><td>" << a << "</td><td>" << b << "</td></tr>";
  };
  hrow("landmarks (&ge; min detections)", em.landmarks_total, hard.landmarks_total);
  hrow("associated detections", em.associated, hard.associated);
  hrow("clutter detections", em.clutter, hard.clutter);
  hrow("reprojection median px", em.reprojection_px.median, hard.reprojection_px.median);
  hrow("reprojection mean px", em.reprojection_px.mean, hard.reprojection_px.mean);
  hrow("reprojection p90 px", em.reprojection_px.p90, hard.reprojection_px.p90);
  hrow("at the estimated poses: median px", em.reprojection_estimated_px.median,
       hard.reprojection_estimated_px.median);
  hrow("at the estimated poses: p90 px", em.reprojection_estimated_px.p90,
       hard.reprojection_estimated_px.p90);
  hrow("keyframe ATE m (no alignment)", em.ate_rmse_m, hard.ate_rmse_m);
  hrow("odometry alone: ATE m", odometry_ate_m, odometry_ate_m);
  hrow("seconds", em.stats.seconds, hard.stats.seconds);
  summary << "</table>";
  for (const auto* r : {&em, &hard}) {
    Json m = Json::object();
    AddStatsJson(r->stats, &m);
    m["landmarks"] = r->landmarks_total;
    Json per = Json::object();
    for (const auto& [c, n] : r->landmarks_per_class) per[names[c]] = n;
    m["landmarks_per_class"] = per;
    m["associated_detections"] = r->associated;
    m["clutter_detections"] = r->clutter;
    m["associated_behind_camera"] = r->behind_camera;
    m["reprojection_px"] = StatsJson(r->reprojection_px);
    m["reprojection_estimated_poses_px"] = StatsJson(r->reprojection_estimated_px);
    m["keyframe_ate_rmse_m"] = r->ate_rmse_m;
    j[r->stats.method] = m;
  }
  *html += "<h2>TUM fr3_long_office_household</h2><p>" + std::to_string(frames.size()) +
           " keyframes (every " + std::to_string(o.tum_every) + "-th RGB frame), " +
           std::to_string(detections) +
           " YOLO boxes; camera poses from the ground truth, odometry with seeded noise.</p>" +
           summary.str() + "<h3>Landmarks per class</h3>" + table.str() + "<div>" + em.svg +
           hard.svg + "</div>";
  return j;
}

// ---- KITTI ----

CameraInfo ReadOrbSlamCamera(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path + ": cannot open");
  std::map<std::string, double> v;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const auto colon = line.find(':');
    if (line.rfind("Camera.", 0) != 0 || colon == std::string::npos) continue;
    try {
      v[line.substr(0, colon)] = std::stod(line.substr(colon + 1));
    } catch (const std::exception&) {
      // Non-numeric camera fields (Camera.type) are not needed.
    }
  }
  for (const char* key :
       {"Camera.fx", "Camera.fy", "Camera.cx", "Camera.cy", "Camera.width", "Camera.height"}) {
    if (v.count(key) == 0) throw ParseError(path, 0, std::string("missing ") + key);
  }
  return CameraInfo::Pinhole(static_cast<uint32_t>(v["Camera.width"]),
                             static_cast<uint32_t>(v["Camera.height"]), v["Camera.fx"],
                             v["Camera.fy"], v["Camera.cx"], v["Camera.cy"]);
}

Json RunKitti(const std::string& seq, const Options& o, std::string* html) {
  const std::string dir = DataPath(kKittiDir);
  const Trajectory poses = ReadKitti(dir + "/orbslam3_poses/" + seq + "/CameraTrajectory.txt");
  const CameraInfo camera = ReadOrbSlamCamera(dir + "/orbslam3_poses/" + seq + "/" + seq + ".yaml");
  const std::vector<KittiLabel> labels = ReadKittiLabels(dir + "/label_02/" + seq + ".txt");
  const std::set<int> parked = StillTracks(labels, poses, "Car", o.parked_deviation_m, 2);
  std::set<int> cars;
  for (const auto& l : labels) {
    if (l.type == "Car" && l.track >= 0) cars.insert(l.track);
  }
  size_t frames = poses.size();
  if (o.kitti_max_frames > 0) frames = std::min(frames, static_cast<size_t>(o.kitti_max_frames));
  std::vector<size_t> frame_of;
  for (size_t f = 0; f < frames; f += static_cast<size_t>(o.kitti_every)) frame_of.push_back(f);
  std::vector<KeyframeInput> keyframes(frame_of.size());
  std::vector<std::vector<int>> track_of(frame_of.size());
  std::map<size_t, size_t> keyframe_of_frame;
  for (size_t k = 0; k < frame_of.size(); ++k) keyframe_of_frame[frame_of[k]] = k;
  int detections = 0;
  std::set<int> seen_tracks;
  for (const KittiLabel& l : labels) {
    if (l.type != "Car" || parked.count(l.track) == 0) continue;
    const auto it = keyframe_of_frame.find(static_cast<size_t>(l.frame));
    if (it == keyframe_of_frame.end()) continue;
    assoc::Detection d;
    d.class_id = 0;
    d.score = 1.0;
    d.z = Eigen::Vector2d((l.box[0] + l.box[2]) / 2, (l.box[1] + l.box[3]) / 2);
    d.box_size_px = Eigen::Vector2d(l.box[2] - l.box[0], l.box[3] - l.box[1]);
    if (!(d.box_size_px.minCoeff() > 0) || !(l.location.z() > assoc::kMinDepthM)) continue;
    d.depth_m = l.location.z();  // as a stereo detector would measure it
    keyframes[it->second].detections.push_back(d);
    track_of[it->second].push_back(l.track);
    seen_tracks.insert(l.track);
    ++detections;
  }
  // Odometry: consecutive ORB-SLAM3 poses as they are (estimates), with the information of
  // the --odometry-sigma-* sigmas.
  for (size_t k = 0; k < frame_of.size(); ++k) {
    keyframes[k].information = OdometryInformation(o);
    if (k > 0) {
      keyframes[k].T_prev_this = poses[frame_of[k - 1]].pose.Inverse() * poses[frame_of[k]].pose;
    }
  }
  std::fprintf(stderr,
               "[kitti %s] %zu keyframes, %d detections of %zu parked cars (%zu Car "
               "tracks)\n",
               seq.c_str(), frame_of.size(), detections, seen_tracks.size(), cars.size());

  // One class: every detection is a car; the labels have no score.
  assoc::DetectorModel model = assoc::DetectorModel::Uniform(1, 1.0);
  model.use_score = false;
  std::vector<int> truth;
  for (const auto& t : track_of) truth.insert(truth.end(), t.begin(), t.end());
  std::vector<Eigen::Vector3d> path;
  for (size_t f : frame_of) path.push_back(poses[f].pose.t);
  // Truth for the plot: each parked track's mean world centre.
  std::map<int, std::pair<Eigen::Vector3d, int>> track_centre;
  for (const KittiLabel& l : labels) {
    if (l.type != "Car" || seen_tracks.count(l.track) == 0) continue;
    if (static_cast<size_t>(l.frame) >= poses.size()) continue;
    auto& [sum, n] = track_centre[l.track];
    if (n == 0) sum.setZero();
    sum += LabelCentreWorld(l, poses);
    ++n;
  }
  Json j = Json::object();
  j["sequence"] = seq;
  j["keyframes"] = frame_of.size();
  j["frame_every"] = o.kitti_every;
  j["max_frames"] = o.kitti_max_frames;
  j["car_tracks"] = cars.size();
  j["parked_tracks"] = parked.size();
  j["parked_tracks_detected"] = seen_tracks.size();
  j["detections"] = detections;
  j["parked_deviation_m"] = o.parked_deviation_m;
  j["box_sigma_fraction"] = assoc::SemanticSlamParams().box_sigma_fraction;
  j["odometry_sigma_t_m"] = o.sigma_t_m;
  j["odometry_sigma_r_rad"] = o.sigma_r_rad;
  j["scores"] =
      "pairwise: a pair of detections is predicted when both have one most-likely "
      "landmark, true when both have one track id";
  std::printf(
      "KITTI tracking %s: %zu keyframes, %d boxes of %zu parked cars (of %zu Car "
      "tracks; parked: every world centre within %g m of its mean), ORB-SLAM3 poses.\n",
      seq.c_str(), frame_of.size(), detections, seen_tracks.size(), cars.size(),
      o.parked_deviation_m);
  // With no box, precision and recall are 1 by convention and mean nothing: say so.
  j["scored"] = detections > 0;
  if (detections == 0) {
    std::printf("  no parked-car box: nothing to score (try a larger --parked-deviation)\n");
  }
  std::printf("%-5s %10s %10s %10s %10s %10s %8s\n", "meth", "precision", "recall", "landmarks",
              "lm>=min", "unassoc", "seconds");
  std::ostringstream table;
  table << std::fixed << std::setprecision(3)
        << "<table border='1' cellpadding='3'><tr><th>method</th><th>pairwise precision</th>"
           "<th>pairwise recall</th><th>landmarks</th><th>landmarks &ge; min detections</th>"
           "<th>unassociated detections</th><th>seconds</th></tr>";
  std::string svgs;
  for (assoc::Method method : {assoc::Method::kEm, assoc::Method::kHard}) {
    assoc::SemanticSlamParams params;
    params.method = method;
    SolveStats stats;
    const assoc::SemanticSlamResults r =
        RunKeyframes(camera, model, params, poses[frame_of.front()].pose, keyframes, o.solve_every,
                     static_cast<size_t>(o.window), "kitti " + seq, 50, &stats);
    std::vector<int> predicted;
    int unassociated = 0;
    for (const auto& m : r.most_likely) {
      for (int l : m) {
        predicted.push_back(l);
        unassociated += l < 0 ? 1 : 0;
      }
    }
    const PairwiseScores s = ScorePairs(predicted, truth);
    int kept = 0;
    std::vector<TopViewPoint> points;
    for (const auto& l : r.landmarks) {
      if (l.detections < o.min_detections) continue;
      ++kept;
      points.push_back({l.position, 0});
    }
    for (const auto& [t, c] : track_centre) points.push_back({c.first / c.second, 1});
    std::printf("%-5s %10.3f %10.3f %10zu %10d %10d %8.2f\n", stats.method.c_str(), s.precision,
                s.recall, r.landmarks.size(), kept, unassociated, stats.seconds);
    table << "<tr><td>" << stats.method << "</td><td>" << s.precision << "</td><td>" << s.recall
          << "</td><td>" << r.landmarks.size() << "</td><td>" << kept << "</td><td>" << unassociated
          << "</td><td>" << stats.seconds << "</td></tr>";
    svgs += TopViewSvg("KITTI " + seq + ", " + stats.method, path, points,
                       {{0, "landmark (>= " + std::to_string(o.min_detections) + " detections)"},
                        {1, "parked car, label mean centre"}},
                       0, 2, false, 20.0);
    Json m = Json::object();
    AddStatsJson(stats, &m);
    m["pairwise_precision"] = s.precision;
    m["pairwise_recall"] = s.recall;
    m["predicted_pairs"] = s.predicted_pairs;
    m["true_pairs"] = s.true_pairs;
    m["correct_pairs"] = s.correct_pairs;
    m["landmarks"] = r.landmarks.size();
    m["landmarks_min_detections"] = kept;
    m["unassociated_detections"] = unassociated;
    j[stats.method] = m;
  }
  std::printf("\n");
  table << "</table>";
  *html += "<h2>KITTI tracking " + seq + "</h2><p>" + std::to_string(detections) + " boxes of " +
           std::to_string(seen_tracks.size()) +
           " parked cars with the label's depth; ORB-SLAM3 camera poses.</p>" + table.str() +
           "<div>" + svgs + "</div>";
  return j;
}

int Main(int argc, char** argv) {
  Options o;
  if (const auto code = ParseArgs(argc, argv, &o)) return *code;
  std::vector<std::string> needed;
  if (o.tum) needed.push_back(std::string(kTumDir) + "/yolo_txts.tar.gz");
  for (const auto& seq : o.kitti)
    needed.push_back(std::string(kKittiDir) + "/label_02/" + seq + ".txt");
  for (const auto& n : needed) {
    if (DataAvailable(n)) continue;
    if (UnderCi()) {
      std::fprintf(stderr, "%s: data missing under CI: %s (set RENDEZVOUS_DATA)\n", kProgram,
                   DataPath(n).c_str());
      return 1;
    }
    std::printf("SKIP: data missing: %s (set RENDEZVOUS_DATA)\n", DataPath(n).c_str());
    return kSkipExitCode;
  }
  fs::create_directories(o.out);
  Json root = Json::object();
  root["benchmark"] = kProgram;
  root["method"] = "Bowman et al. ICRA 2017 (association::SemanticSlam), EM and hard";
  root["quick"] = o.quick;
  std::string html =
      "<!DOCTYPE html><html><head><meta charset='utf-8'><title>Data association on real "
      "detections</title></head><body style='font-family:sans-serif'><h1>Probabilistic data "
      "association (Bowman et al. ICRA 2017): EM against hard</h1>";
  if (o.tum) root["tum"] = RunTum(o, &html);
  Json kitti = Json::object();
  for (const auto& seq : o.kitti) kitti[seq] = RunKitti(seq, o, &html);
  if (!o.kitti.empty()) root["kitti"] = kitti;
  html += "</body></html>\n";
  {
    std::ofstream out(o.out + "/report.html");
    if (!(out << html)) throw IoError(o.out + "/report.html: cannot write");
  }
  WriteJsonFile(root, o.json_path);
  std::fprintf(stderr, "[association_real] wrote %s/report.html and %s\n", o.out.c_str(),
               o.json_path.c_str());
  return 0;
}

}  // namespace
}  // namespace rendezvous::bench

int main(int argc, char** argv) {
  try {
    return rendezvous::bench::Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rendezvous_bench_association_real: %s\n", e.what());
    return 1;
  }
}
