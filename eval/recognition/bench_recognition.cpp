// Recognition benchmark: finds the milk-carton model in the PCL scene (pose, fitness, time),
// shows that wrong models are rejected, and measures known-model pose errors on simulator
// worlds (true detections accepted, false positives rejected, ms per alignment).
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "rendezvous/interfaces/command_line.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/objects/model_alignment.h"
#include "rendezvous/objects/point_cloud_io.h"
#include "rendezvous/objects/segmentation.h"
#include "rendezvous/simulator/object_world.h"

namespace {

using rendezvous::Pose3;
using Points = std::vector<Eigen::Vector3f>;
namespace obj = rendezvous::objects;
namespace sim = rendezvous::simulator;

constexpr double kPi = 3.14159265358979323846;

struct Options {
  std::string data;
  int seeds = 2;
  int stride = 3;
  bool skip_milk = false, skip_sim = false;
  int per_class = 0;            ///< > 0: the per-class acceptance table over this many detections
  int first_seed = 101;         ///< first world of the per-class table
  std::string method = "both";  ///< upright, yaw_sweep or both (side by side)
  bool verbose = false;         ///< one line per alignment of the table on stderr
  double min_right_pct = 0;     ///< table: fail when a method's accepted-and-right share is lower
};

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
}

Points Select(const Points& p, const std::vector<int>& idx) {
  Points out;
  for (int i : idx) out.push_back(p[i]);
  return out;
}

void PrintPose(const Pose3& T) {
  const Eigen::Quaterniond q = T.Quaternion();
  // Z-Y-X (yaw, pitch, roll) angles.
  const Eigen::Matrix3d& R = T.R;
  const Eigen::Vector3d ypr =
      Eigen::Vector3d(std::atan2(R(1, 0), R(0, 0)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)),
                      std::atan2(R(2, 1), R(2, 2))) *
      180 / kPi;
  std::printf(
      "  t = [%.4f %.4f %.4f] m, q_xyzw = [%.4f %.4f %.4f %.4f], yaw/pitch/roll = %.2f %.2f %.2f "
      "deg\n",
      T.t.x(), T.t.y(), T.t.z(), q.x(), q.y(), q.z(), q.w(), ypr[0], ypr[1], ypr[2]);
}

// Best accepted alignment of the model over the scene's object candidates (plane removed,
// Euclidean clusters). Returns the cluster index or -1.
int FindInScene(const Points& model, const Points& scene, const std::vector<obj::Segment>& clusters,
                obj::ModelAlignmentSummary* best, double* ms) {
  int found = -1;
  const auto t0 = std::chrono::steady_clock::now();
  for (size_t c = 0; c < clusters.size(); ++c) {
    // milk.pcd is one view of the carton from this scene's sensor: nearly all of it must be
    // seen (the default 0.5 is for full models seen partly).
    obj::ModelAlignmentParams p;
    p.min_model_coverage = 0.9;
    const obj::ModelAlignmentSummary a =
        obj::AlignModel(model, Select(scene, clusters[c].indices), p);
    if (a.termination == obj::ModelAlignmentTermination::kAligned &&
        (found < 0 || a.fitness_rmse_m < best->fitness_rmse_m)) {
      *best = a;
      found = static_cast<int>(c);
    }
  }
  *ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return found;
}

bool Milk(const Options& o) {
  const std::string dir = o.data + "/point_clouds/pcl_test/";
  const Points model = obj::ReadPcdPoints(dir + "milk.pcd");
  const Points scene = obj::ReadPcdPoints(dir + "milk_cartoon_all_small_clorox.pcd");
  std::printf("milk: model %zu points, scene %zu finite points\n", model.size(), scene.size());
  obj::SegmentParams sp;
  sp.min_points = 200;
  auto t0 = std::chrono::steady_clock::now();
  const std::vector<obj::Segment> clusters = obj::SegmentScene(scene, sp);
  const double seg_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("  scene segmentation: %zu clusters in %.0f ms\n", clusters.size(), seg_ms);
  bool ok = true;
  obj::ModelAlignmentSummary a;
  double ms = 0;
  const int c = FindInScene(model, scene, clusters, &a, &ms);
  if (c < 0) {
    std::printf("  FAIL: milk carton not found\n");
    return false;
  }
  std::printf(
      "  found in cluster %d (%zu points): fitness RMSE %.4f m, inlier ratio %.3f, %.0f ms "
      "(all clusters), %.0f ms for the accepted alignment\n",
      c, clusters[c].indices.size(), a.fitness_rmse_m, a.inlier_ratio, ms, a.time_ms);
  std::printf("  T_scene_model (model frame = the PCD's own frame):\n");
  PrintPose(a.T_scene_model);
  // The same model moved by a known transform must be found at the inverse of that transform.
  const Pose3 T_moved(
      Eigen::AngleAxisd(0.8, Eigen::Vector3d(0.2, 1, 0.3).normalized()).toRotationMatrix(),
      Eigen::Vector3d(0.3, -0.2, 0.5));
  Points moved;
  for (const Eigen::Vector3f& p : model)
    moved.push_back((T_moved * p.cast<double>()).cast<float>());
  obj::ModelAlignmentSummary b;
  const int c2 = FindInScene(moved, scene, clusters, &b, &ms);
  if (c2 < 0) {
    std::printf("  FAIL: moved milk model not found\n");
    ok = false;
  } else {
    const Pose3 err = (b.T_scene_model * T_moved).Inverse() * a.T_scene_model;
    std::printf(
        "  moved model: found, fitness %.4f m, consistency with the unmoved pose %.4f m, %.2f "
        "deg\n",
        b.fitness_rmse_m, err.t.norm(), Eigen::AngleAxisd(err.R).angle() * 180 / kPi);
  }
  // Wrong models: a box and a cylinder of other sizes, and the milk without its cluster.
  Points box, cyl;
  for (double u = -0.5; u <= 0.5; u += 0.02)
    for (double v = -0.5; v <= 0.5; v += 0.02)
      for (int f = 0; f < 6; ++f) {
        Eigen::Vector3d p;
        const int axis = f / 2;
        p[axis] = f % 2 ? 0.5 : -0.5;
        p[(axis + 1) % 3] = u;
        p[(axis + 2) % 3] = v;
        box.push_back(p.cwiseProduct(Eigen::Vector3d(0.40, 0.30, 0.05)).cast<float>());
      }
  for (double z = -0.15; z <= 0.15; z += 0.005)
    for (int k = 0; k < 60; ++k)
      cyl.emplace_back(0.04 * std::cos(k * kPi / 30), 0.04 * std::sin(k * kPi / 30), z);
  obj::ModelAlignmentSummary w;
  for (const auto& [name, m] : {std::pair<const char*, const Points*>{"box 0.40x0.30x0.05", &box},
                                {"cylinder d0.08 h0.3", &cyl}}) {
    const int cw = FindInScene(*m, scene, clusters, &w, &ms);
    std::printf("  wrong model %s: %s (%.0f ms)\n", name,
                cw < 0 ? "rejected on every cluster" : "ACCEPTED", ms);
    if (cw >= 0)
      std::printf("    on cluster %d: fitness %.4f, inliers %.3f, coverage %.3f\n", cw,
                  w.fitness_rmse_m, w.inlier_ratio, w.model_coverage);
    ok &= cw < 0;
  }
  std::vector<obj::Segment> without;
  for (size_t i = 0; i < clusters.size(); ++i) {
    // Crop the carton: its cluster and any fragment within 0.2 m of it.
    if ((clusters[i].centroid_camera - clusters[c].centroid_camera).norm() >= 0.2)
      without.push_back(clusters[i]);
  }
  const int cw = FindInScene(model, scene, without, &w, &ms);
  std::printf(
      "  milk model on the scene cropped to exclude the carton (%zu of %zu clusters left): %s\n",
      without.size(), clusters.size(), cw < 0 ? "rejected on every cluster" : "ACCEPTED");
  ok &= cw < 0;
  return ok;
}

// Yaw symmetries of a class from its parts (see objects_test's sim_helpers.h).
double RotationError(const Eigen::Matrix3d& R_est, const Eigen::Matrix3d& R_true,
                     const sim::ObjectClass& cls) {
  const bool continuous =
      std::all_of(cls.parts.begin(), cls.parts.end(), [](const sim::Primitive& p) {
        return p.shape == sim::Shape::kCylinder && p.center.head<2>().norm() < 1e-6;
      });
  if (continuous) return std::acos(std::clamp(R_est.col(2).dot(R_true.col(2)), -1.0, 1.0));
  double best = kPi;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Matrix3d Rk =
        Eigen::AngleAxisd(k * kPi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    bool symmetric = true;
    for (const sim::Primitive& p : cls.parts) {
      const Eigen::Vector3d c = Rk * p.center;
      const Eigen::Vector3d s =
          k % 2 ? Eigen::Vector3d(p.size.y(), p.size.x(), p.size.z()) : p.size;
      bool found = false;
      for (const sim::Primitive& q : cls.parts)
        found |= q.shape == p.shape && (q.center - c).norm() < 1e-6 && (q.size - s).norm() < 1e-6;
      symmetric &= found;
    }
    if (symmetric)
      best = std::min(best, Eigen::AngleAxisd((R_true * Rk).transpose() * R_est).angle());
  }
  return best;
}

void Simulator(const Options& o) {
  std::vector<double> t_err, r_err, ms;
  int n_true = 0, acc_true = 0, n_fp = 0, acc_fp = 0, seg_fail = 0;
  for (int seed = 1; seed <= o.seeds; ++seed) {
    sim::ObjectWorldParams p;
    p.seed = static_cast<uint64_t>(seed);
    p.num_robots = 2;
    p.objects_per_class = 2;
    p.hub_visits = 1;
    const sim::ObjectWorld w = sim::MakeObjectWorld(p);
    obj::SegmentParams sp;
    sp.up_camera = w.camera.T_robot_camera.R.transpose() * Eigen::Vector3d::UnitZ();
    obj::ModelAlignmentParams ap;
    ap.use_global = false;
    for (const sim::RobotRun& run : w.robots) {
      for (size_t k = 0; k < run.keyframes.size(); k += static_cast<size_t>(o.stride)) {
        const sim::Keyframe& kf = run.keyframes[k];
        for (const sim::Detection& d : kf.detections) {
          const bool truth = d.object_id >= 0;
          (truth ? n_true : n_fp)++;
          const obj::Segment s = obj::SegmentDetection(kf.points, d.box, w.camera, sp);
          if (s.termination != obj::SegmentationTermination::kSegmented) {
            seg_fail += truth;
            continue;
          }
          obj::InitialGuess g;
          g.T_scene_model = Pose3(w.camera.T_robot_camera.R.transpose(), s.centroid_camera);
          const obj::ModelAlignmentSummary a = obj::AlignModel(w.classes[d.class_id].model_points,
                                                               Select(kf.points, s.indices), ap, g);
          ms.push_back(a.time_ms);
          if (a.termination != obj::ModelAlignmentTermination::kAligned) continue;
          if (!truth) {
            ++acc_fp;
            continue;
          }
          ++acc_true;
          const sim::ObjectInstance& inst = w.objects[d.object_id];
          const Pose3 T = run.T_world_robot[k] * w.camera.T_robot_camera * a.T_scene_model;
          t_err.push_back((T.t - inst.T_world_object.t).norm());
          r_err.push_back(RotationError(T.R, inst.T_world_object.R, w.classes[inst.class_id]) *
                          180 / kPi);
        }
      }
    }
  }
  std::printf(
      "simulator: %d worlds, every %d-th keyframe, guided alignment (yaw hypotheses + ICP)\n",
      o.seeds, o.stride);
  std::printf("  true detections: %d, accepted %d (%.1f%%), segmentation failed %d\n", n_true,
              acc_true, n_true ? 100.0 * acc_true / n_true : 0.0, seg_fail);
  std::printf("  false positives: %d, rejected %d (%.1f%%)\n", n_fp, n_fp - acc_fp,
              n_fp ? 100.0 * (n_fp - acc_fp) / n_fp : 0.0);
  std::printf(
      "  accepted pose error: translation median %.3f m, p95 %.3f m; rotation median %.2f deg, p95 "
      "%.2f deg\n",
      Percentile(t_err, 0.5), Percentile(t_err, 0.95), Percentile(r_err, 0.5),
      Percentile(r_err, 0.95));
  int good = 0;
  for (size_t i = 0; i < t_err.size(); ++i) good += t_err[i] < 0.05 && r_err[i] < 5.0;
  std::printf("  accepted within 5 cm and 5 deg: %d of %zu\n", good, t_err.size());
  std::printf("  time per alignment: median %.2f ms, p95 %.2f ms\n", Percentile(ms, 0.5),
              Percentile(ms, 0.95));
}

// One simulated detection aligned by one method.
struct Trial {
  int cls = 0;
  bool truth = false, segmented = false, accepted = false;
  double t_err = 0, r_err_deg = 0, ms = 0;
  std::string termination;
};

struct Tally {
  int n = 0, segmented = 0, accepted = 0, wrong = 0;
  std::vector<double> t, r, ms;
  void Add(const Trial& x) {
    ++n;
    segmented += x.segmented;
    if (x.segmented) ms.push_back(x.ms);
    if (!x.accepted) return;
    ++accepted;
    wrong += x.t_err > 0.05 || x.r_err_deg > 10.0;
    t.push_back(x.t_err);
    r.push_back(x.r_err_deg);
  }
};

obj::ModelAlignmentParams MethodParams(const std::string& method) {
  obj::ModelAlignmentParams ap;
  ap.use_global = false;  // as the object mapper: the upright guess and its yaws
  ap.max_scene_points = 600;
  ap.method = method == "upright" ? obj::ModelAlignmentMethod::kUpright
                                  : obj::ModelAlignmentMethod::kYawSweep;
  return ap;
}

// The per-class acceptance table: worlds from first_seed on until every class has per_class
// true detections (and per_class false positives are collected), each aligned by every method.
bool PerClassTable(const Options& o) {
  std::vector<std::string> methods;
  if (o.method == "both")
    methods = {"upright", "yaw_sweep"};
  else
    methods = {o.method};
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::string> names;
  std::vector<int> count;
  int n_fp = 0, worlds = 0;
  std::vector<std::vector<Trial>> trials(methods.size());
  std::vector<std::map<std::string, int>> reasons(methods.size());
  for (int seed = o.first_seed;; ++seed) {
    sim::ObjectWorldParams p;
    p.seed = static_cast<uint64_t>(seed);
    p.num_robots = 2;
    p.objects_per_class = 2;
    p.hub_visits = 1;
    const sim::ObjectWorld w = sim::MakeObjectWorld(p);
    ++worlds;
    if (names.empty()) {
      for (const sim::ObjectClass& c : w.classes) names.push_back(c.name);
      count.assign(names.size(), 0);
    }
    obj::SegmentParams sp;
    sp.up_camera = w.camera.T_robot_camera.R.transpose() * Eigen::Vector3d::UnitZ();
    for (const sim::RobotRun& run : w.robots) {
      for (size_t k = 0; k < run.keyframes.size(); k += static_cast<size_t>(o.stride)) {
        const sim::Keyframe& kf = run.keyframes[k];
        for (const sim::Detection& d : kf.detections) {
          const bool truth = d.object_id >= 0;
          if (truth && count[d.class_id] >= o.per_class) continue;
          if (!truth && n_fp >= o.per_class) continue;
          (truth ? count[d.class_id] : n_fp)++;
          const obj::Segment s = obj::SegmentDetection(kf.points, d.box, w.camera, sp);
          for (size_t m = 0; m < methods.size(); ++m) {
            Trial x;
            x.cls = static_cast<int>(d.class_id);
            x.truth = truth;
            x.segmented = s.termination == obj::SegmentationTermination::kSegmented;
            if (!x.segmented) {
              x.termination = "segmentation";
              if (truth) reasons[m][x.termination]++;
              trials[m].push_back(x);
              continue;
            }
            obj::InitialGuess g;
            g.T_scene_model = Pose3(w.camera.T_robot_camera.R.transpose(), s.centroid_camera);
            // The robots and the objects stand on the floor (z = 0 in the robot frame).
            const Pose3 T_camera_robot = w.camera.T_robot_camera.Inverse();
            const Eigen::Vector3d up = T_camera_robot.R.col(2);
            g.support_plane_scene =
                Eigen::Vector4d(up.x(), up.y(), up.z(), -up.dot(T_camera_robot.t));
            const obj::ModelAlignmentSummary a =
                obj::AlignModel(w.classes[d.class_id].model_points, Select(kf.points, s.indices),
                                MethodParams(methods[m]), g);
            x.ms = a.time_ms;
            x.accepted = a.termination == obj::ModelAlignmentTermination::kAligned;
            x.termination = obj::ToString(a.termination);
            if (truth) {
              const sim::ObjectInstance& inst = w.objects[d.object_id];
              const Pose3 T = run.T_world_robot[k] * w.camera.T_robot_camera * a.T_scene_model;
              x.t_err = (T.t - inst.T_world_object.t).norm();
              x.r_err_deg =
                  RotationError(T.R, inst.T_world_object.R, w.classes[inst.class_id]) * 180 / kPi;
              reasons[m][x.accepted && (x.t_err > 0.05 || x.r_err_deg > 10.0)
                             ? std::string("aligned_wrong")
                             : x.termination]++;
            }
            if (o.verbose)
              std::fprintf(stderr,
                           "%s %s %s pts=%zu %s t=%.3f r=%.1f in=%.2f rmse=%.4f cov=%.2f amb=%.2f "
                           "sym=%d %s\n",
                           methods[m].c_str(), truth ? "TRUE" : "FP", names[d.class_id].c_str(),
                           s.indices.size(), x.termination.c_str(), x.t_err, x.r_err_deg,
                           a.inlier_ratio, a.fitness_rmse_m, a.model_coverage, a.ambiguity_ratio,
                           a.yaw_symmetry_order, a.message.c_str());
            trials[m].push_back(x);
          }
        }
      }
    }
    std::fprintf(stderr, "  world %d: %.0f s, true detections per class:", seed,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    for (int c : count) std::fprintf(stderr, " %d", c);
    std::fprintf(stderr, ", false positives %d\n", n_fp);
    bool done = true;  // false positives: those of the same worlds, at most per_class
    for (int c : count) done &= c >= o.per_class;
    if (done || worlds >= 1000) break;
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "\nper-class acceptance table: %d true detections per class, %d false positives, worlds "
      "(seeds) %d..%d, every %d-th keyframe, %.0f s wall\n",
      o.per_class, n_fp, o.first_seed, o.first_seed + worlds - 1, o.stride, wall_s);
  std::printf(
      "  accepted = true detections aligned (segmentation failures count as not accepted); wrong "
      "= accepted with error > 10 deg or > 5 cm (rotation error up to the class's yaw "
      "symmetry)\n");
  std::printf("  %-9s %-8s %6s %6s %9s %8s %9s %9s %9s %9s %8s\n", "method", "class", "n", "seg",
              "accepted", "wrong", "t_med_cm", "t_p95_cm", "r_med_deg", "r_p95_deg", "ms_med");
  for (size_t m = 0; m < methods.size(); ++m) {
    std::vector<Tally> per(names.size());
    Tally all, fp;
    for (const Trial& x : trials[m]) {
      if (!x.truth) {
        fp.Add(x);
        continue;
      }
      per[x.cls].Add(x);
      all.Add(x);
    }
    auto row = [&](const std::string& name, const Tally& t) {
      std::printf("  %-9s %-8s %6d %6d %8.1f%% %7.1f%% %9.2f %9.2f %9.2f %9.2f %8.2f\n",
                  methods[m].c_str(), name.c_str(), t.n, t.segmented,
                  t.n ? 100.0 * t.accepted / t.n : 0.0,
                  t.accepted ? 100.0 * t.wrong / t.accepted : 0.0, 100 * Percentile(t.t, 0.5),
                  100 * Percentile(t.t, 0.95), Percentile(t.r, 0.5), Percentile(t.r, 0.95),
                  Percentile(t.ms, 0.5));
    };
    for (size_t c = 0; c < names.size(); ++c) row(names[c], per[c]);
    row("all", all);
    std::printf("  %-9s %-8s %6d %6d  rejected %.1f%% (accepted %d)\n", methods[m].c_str(),
                "false_pos", fp.n, fp.segmented, fp.n ? 100.0 * (fp.n - fp.accepted) / fp.n : 0.0,
                fp.accepted);
  }
  bool ok = true;
  for (size_t m = 0; m < methods.size(); ++m) {
    int n = 0, right = 0;
    for (const Trial& x : trials[m]) {
      if (!x.truth) continue;
      ++n;
      right += x.accepted && x.t_err <= 0.05 && x.r_err_deg <= 10.0;
    }
    const double pct = n ? 100.0 * right / n : 0.0;
    std::printf("  %s: accepted and right %d of %d true detections (%.1f%%)%s\n",
                methods[m].c_str(), right, n, pct,
                pct < o.min_right_pct ? " BELOW --min-right" : "");
    ok &= pct >= o.min_right_pct;
  }
  for (size_t m = 0; m < methods.size(); ++m) {
    std::printf("  %s: true detections by outcome:", methods[m].c_str());
    for (const auto& [k, v] : reasons[m]) std::printf(" %s %d", k.c_str(), v);
    std::printf("\n");
  }
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (const char* d = std::getenv("RENDEZVOUS_DATA"))
    o.data = d;
  else if (const char* d2 = std::getenv("RENDEZVOUS_DATA_DEFAULT"))
    o.data = d2;
  std::string data_flag;
  CLI::App app("", "rendezvous_bench_recognition");
  rendezvous::cli::Describe(
      &app,
      "rendezvous_bench_recognition [--data DIR] [--seeds N] [--keyframe-stride K]\n"
      "                                    [--no-milk] [--no-sim] [--per-class N]\n"
      "                                    [--first-seed S] [--method M] [--verbose]\n"
      "                                    [--min-right PCT]",
      "",
      "Exit code 1 when the milk carton is not found, a wrong model is accepted or the table\n"
      "falls below --min-right.");
  app.add_option("--data", data_flag,
                 "shared datasets (default $RENDEZVOUS_DATA, then\n"
                 "$RENDEZVOUS_DATA_DEFAULT); reads point_clouds/pcl_test/")
      ->option_text("DIR");
  app.add_option("--seeds", o.seeds, "simulator worlds (seeds 1..N, default 2)")->option_text("N");
  app.add_option("--keyframe-stride", o.stride, "every K-th keyframe of each robot (default 3)")
      ->option_text("K");
  app.add_flag("--no-milk", o.skip_milk, "skip the PCL milk-carton scene");
  app.add_flag("--no-sim", o.skip_sim, "skip the simulator worlds");
  app.add_option("--per-class", o.per_class,
                 "also the per-class acceptance table over N true detections per\n"
                 "class and the false positives of the same worlds, at most N\n"
                 "(default 0: no table)")
      ->option_text("N");
  app.add_option("--first-seed", o.first_seed,
                 "first simulator world of the per-class table (default 101)")
      ->option_text("S");
  app.add_option("--method", o.method,
                 "alignment of the per-class table: upright, yaw_sweep (the\n"
                 "previous method) or both side by side (default both)")
      ->check(CLI::IsMember({"upright", "yaw_sweep", "both"}))
      ->option_text("M");
  app.add_flag("--verbose", o.verbose, "one line per alignment of the table on stderr");
  app.add_option("--min-right", o.min_right_pct,
                 "exit code 1 when a method of the table accepts, within 5 cm and\n"
                 "10 deg, fewer than PCT percent of the true detections (default 0)")
      ->option_text("PCT");
  if (const auto code = rendezvous::cli::Parse(app, argc, argv)) return *code;
  if (!data_flag.empty() && !std::getenv("RENDEZVOUS_DATA"))
    o.data = data_flag;  // the environment wins, as in tests
  o.stride = std::max(1, o.stride);
  bool ok = true;
  try {
    if (!o.skip_milk) ok &= Milk(o);
    if (!o.skip_sim) Simulator(o);
    if (o.per_class > 0) ok &= PerClassTable(o);
  } catch (const rendezvous::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  std::printf("%s\n", ok ? "PASS" : "FAIL");
  return ok ? 0 : 1;
}
