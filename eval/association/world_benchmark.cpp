// Probabilistic data association (Bowman et al., "Probabilistic data association for semantic
// SLAM", ICRA 2017; association::SemanticSlam) on the built-in simulator's object world: one
// robot maps a room by lawnmower lanes with the simulator's noisy odometry and its detector
// (pixel boxes of the rays that hit an object, the depth of their points, misses, false
// positives); the benchmark adds class confusion. Two scenes: `easy` (one object per class, no
// confusion, few false positives) and `ambiguous` (several objects of each class within a few
// metres, confusion, many false positives). EM against hard association on landmark count
// error, landmark position RMSE, ATE and association accuracy, scored one-to-one against the
// world's objects (synthetic::Evaluate). By default the map knows the classes' sizes (the extent
// model, --no-extent without): the depth of a box's visible points is moved to the object
// centre (association::ObjectCentreDepth) and kept as a depth factor, and landmarks of a class
// closer than its smaller footprint side merge (SemanticSlamParams::class_min_separation_m).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "rendezvous/association/semantic_slam.h"
#include "rendezvous/association/synthetic_scene.h"
#include "rendezvous/interfaces/command_line.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/interfaces/params.h"
#include "rendezvous/simulator/object_world.h"

namespace rendezvous::bench {
namespace {

namespace assoc = rendezvous::association;
constexpr const char* kProgram = "rendezvous_bench_association_world";

struct SceneSpec {
  std::string name;
  int objects_per_class = 1;
  double class_correct = 1.0;         ///< a detection keeps its true class
  double false_positive_rate = 0.05;  ///< the simulator's, per keyframe
};

struct Options {
  int seeds = 4;
  double room_m = 12.0;
  bool quick = false;
  std::string json_path;
  std::string params_path;  ///< SemanticSlamParams YAML (method is set per run)
  /// The extent model (association::ObjectCentreDepth): each detection's depth moved from its
  /// visible points to the object centre with its class's known size, and kept as a depth
  /// factor. Off: the depth of the visible points only places new landmarks.
  bool extent_model = true;
  double depth_sigma_fraction = 0.02;  ///< the sensor's share of the depth sigma
};

std::optional<int> ParseArgs(int argc, char** argv, Options* o) {
  CLI::App app("", kProgram);
  cli::Describe(&app, std::string(kProgram) + " [--seeds 4] [--room 12] [--quick] [--json OUT]",
                "EM against hard data association (Bowman et al. ICRA 2017) on the built-in\n"
                "simulator's object world: an easy scene and an ambiguous one (several objects\n"
                "of each class, class confusion, false positives). Prints a table per scene and\n"
                "writes every number to --json.");
  app.add_option("--seeds", o->seeds, "worlds per scene (seeds 1..N)")->check(CLI::Range(1, 100));
  app.add_option("--room", o->room_m, "room side, metres")->check(CLI::Range(8.0, 40.0));
  app.add_flag("--quick", o->quick, "one seed, a 10 m room (smoke test)");
  app.add_flag("!--no-extent", o->extent_model,
               "no extent model: the depth of a box's visible points only places a new landmark\n"
               "(default: moved to the object centre by its class's size, and a depth factor)");
  app.add_option("--depth-sigma-fraction", o->depth_sigma_fraction,
                 "extent model: the sensor's depth sigma as a fraction of the depth")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--json", o->json_path, "write the results here");
  app.add_option("--params", o->params_path,
                 "SemanticSlamParams YAML (association/semantic_slam.h; `method` is ignored)");
  if (const auto code = cli::Parse(app, argc, argv)) return code;
  if (o->quick) {
    o->seeds = 1;
    o->room_m = 10.0;
  }
  return std::nullopt;
}

// The world's robot 0 as a scene: its true poses, the simulator's odometry, and its detections
// as boxes (centre, size, the depth of the box's points along the optical axis) whose class is
// confused with probability 1 - class_correct (uniformly to another class).
// With `o.extent_model`, the depth becomes the object centre's (ObjectCentreDepth, the detected
// class's size: the estimator does not know the true class) with a depth factor.
assoc::synthetic::Scene SceneFromWorld(const simulator::ObjectWorld& w, double class_correct,
                                       uint32_t seed, const Options& o) {
  assoc::synthetic::Scene s;
  s.camera = w.camera;
  const int classes = static_cast<int>(w.classes.size());
  s.model = assoc::DetectorModel::Uniform(classes, class_correct);
  std::map<int64_t, int> index_of;
  for (const auto& o : w.objects) {
    index_of[o.id] = static_cast<int>(s.objects.size());
    s.objects.push_back({o.T_world_object.t, static_cast<int>(o.class_id)});
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const simulator::RobotRun& run = w.robots.at(0);
  for (size_t k = 0; k < run.keyframes.size(); ++k) {
    const simulator::Keyframe& in = run.keyframes[k];
    assoc::synthetic::Keyframe kf;
    kf.T_world_robot = run.T_world_robot[k];
    kf.T_prev_this = in.T_prev_this;
    kf.information = k == 0 ? Matrix6::Identity() : in.information;
    for (const simulator::Detection& d : in.detections) {
      if (!(d.box.Width() > 0 && d.box.Height() > 0)) continue;
      assoc::Detection det;
      det.kind = assoc::MeasurementKind::kBox;
      det.class_id = static_cast<int>(d.class_id);
      if (classes > 1 && unit(rng) > class_correct) {
        const int other = static_cast<int>(unit(rng) * (classes - 1)) % (classes - 1);
        det.class_id = other >= det.class_id ? other + 1 : other;
      }
      det.score = d.score;
      det.z = Eigen::Vector2d(0.5 * (d.box.u_min + d.box.u_max), 0.5 * (d.box.v_min + d.box.v_max));
      det.box_size_px = Eigen::Vector2d(d.box.Width(), d.box.Height());
      if (d.num_points > 0 && d.centroid_camera.z() > 0) {
        det.depth_m = d.centroid_camera.z();
        if (o.extent_model) {
          det.depth_m = assoc::ObjectCentreDepth(w.camera, det.z, det.depth_m,
                                                 w.classes.at(det.class_id).extent,
                                                 o.depth_sigma_fraction, &det.depth_sigma_m);
        }
      }
      kf.detections.push_back(det);
      const auto it = index_of.find(d.object_id);
      kf.truth.push_back(d.object_id >= 0 && it != index_of.end() ? it->second : -1);
    }
    s.keyframes.push_back(std::move(kf));
  }
  return s;
}

struct Run {
  std::string scene, method;
  uint32_t seed = 0;
  int objects = 0, keyframes = 0, detections = 0;
  assoc::synthetic::Metrics metrics;
  int em_iterations = 0, approximate_e_steps = 0, e_steps = 0;
  bool converged = false;
  double seconds = 0.0;
};

Json ToJson(const Run& r) {
  Json j = Json::object();
  j["scene"] = r.scene;
  j["method"] = r.method;
  j["seed"] = r.seed;
  j["objects"] = r.objects;
  j["keyframes"] = r.keyframes;
  j["detections"] = r.detections;
  j["estimated_landmarks"] = r.metrics.estimated_landmarks;
  j["landmark_count_error"] = r.metrics.landmark_count_error;
  j["matched"] = r.metrics.matched;
  j["position_rmse_m"] = r.metrics.position_rmse_m;
  j["ate_m"] = r.metrics.ate_m;
  j["association_accuracy"] = r.metrics.association_accuracy;
  j["false_positive_rejection"] = r.metrics.false_positive_rejection;
  j["true_as_clutter"] = r.metrics.true_as_clutter;
  j["em_iterations"] = r.em_iterations;
  j["converged"] = r.converged;
  j["e_steps"] = r.e_steps;
  j["approximate_e_steps"] = r.approximate_e_steps;
  j["seconds"] = r.seconds;
  return j;
}

int Main(int argc, char** argv) {
  Options o;
  if (const auto code = ParseArgs(argc, argv, &o)) return *code;
  assoc::SemanticSlamParams base;
  if (!o.params_path.empty())
    base = assoc::SemanticSlamParams::FromParams(ParamNode::LoadFile(o.params_path));
  const std::vector<SceneSpec> specs = {{"easy", 1, 1.0, 0.05}, {"ambiguous", 4, 0.85, 0.3}};
  std::vector<Run> runs;
  Json root = Json::object();
  root["benchmark"] = kProgram;
  root["room_m"] = o.room_m;
  root["extent_model"] = o.extent_model;
  root["depth_sigma_fraction"] = o.depth_sigma_fraction;
  for (const SceneSpec& spec : specs) {
    for (int seed = 1; seed <= o.seeds; ++seed) {
      simulator::ObjectWorldParams wp;
      wp.seed = static_cast<uint64_t>(seed);
      wp.num_robots = 1;
      wp.room_x_m = wp.room_y_m = o.room_m;
      wp.hub_visits = 0;
      wp.objects_per_class = spec.objects_per_class;
      wp.object_clearance_m = 0.2;
      wp.detector.false_positive_rate = spec.false_positive_rate;
      const simulator::ObjectWorld world = simulator::MakeObjectWorld(wp);
      const assoc::synthetic::Scene scene =
          SceneFromWorld(world, spec.class_correct, static_cast<uint32_t>(1000 + seed), o);
      int detections = 0;
      for (const auto& kf : scene.keyframes) detections += static_cast<int>(kf.detections.size());
      for (assoc::Method method : {assoc::Method::kEm, assoc::Method::kHard}) {
        assoc::SemanticSlamParams params = base;
        params.method = method;
        if (o.extent_model && params.class_min_separation_m.empty()) {
          // Two objects of a class stand at least its smaller footprint side apart.
          for (const auto& c : world.classes) {
            params.class_min_separation_m.push_back(std::min(c.extent.x(), c.extent.y()));
          }
        }
        const auto start = std::chrono::steady_clock::now();
        const assoc::SemanticSlamResults r = assoc::synthetic::RunScene(scene, params, 10, 30);
        Run run;
        run.scene = spec.name;
        run.method = assoc::ToString(method);
        run.seed = static_cast<uint32_t>(seed);
        run.objects = static_cast<int>(scene.objects.size());
        run.keyframes = static_cast<int>(scene.keyframes.size());
        run.detections = detections;
        run.metrics = assoc::synthetic::Evaluate(scene, r);
        run.em_iterations = r.em_iterations;
        run.converged = r.converged;
        run.e_steps = r.e_steps;
        run.approximate_e_steps = r.approximate_e_steps;
        run.seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::fprintf(
            stderr, "[association_world] %s seed %d %-4s: %d keyframes, %d detections, %.1f s\n",
            spec.name.c_str(), seed, run.method.c_str(), run.keyframes, detections, run.seconds);
        runs.push_back(run);
      }
    }
  }
  std::printf(
      "Object world, one robot, %g m room; landmarks with >= 3 most-likely detections,\n"
      "matched one-to-one to the objects within 1.5 m; extent model %s.\n\n",
      o.room_m, o.extent_model ? "on" : "off");
  std::printf("%-9s %-4s %5s %8s %10s %6s %8s %9s %9s %8s %8s %7s\n", "scene", "meth", "seed",
              "objects", "landmarks", "count", "rmse m", "ate m", "assoc acc", "clutter", "fp rej",
              "approx");
  for (const Run& r : runs) {
    std::printf("%-9s %-4s %5u %8d %10d %6d %8.3f %9.3f %9.3f %8.3f %8.3f %4d/%d\n",
                r.scene.c_str(), r.method.c_str(), r.seed, r.objects, r.metrics.estimated_landmarks,
                r.metrics.landmark_count_error, r.metrics.position_rmse_m, r.metrics.ate_m,
                r.metrics.association_accuracy, r.metrics.true_as_clutter,
                r.metrics.false_positive_rejection, r.approximate_e_steps, r.e_steps);
  }
  Json mean = Json::object();
  std::printf("\n%-9s %-4s %12s %8s %9s %9s\n", "mean", "meth", "count error", "rmse m", "ate m",
              "assoc acc");
  for (const SceneSpec& spec : specs) {
    for (const std::string method : {"em", "hard"}) {
      double count = 0, rmse = 0, ate = 0, acc = 0;
      int n = 0;
      for (const Run& r : runs) {
        if (r.scene != spec.name || r.method != method) continue;
        count += r.metrics.landmark_count_error;
        rmse += r.metrics.position_rmse_m;
        ate += r.metrics.ate_m;
        acc += r.metrics.association_accuracy;
        ++n;
      }
      std::printf("%-9s %-4s %12.2f %8.3f %9.3f %9.3f\n", spec.name.c_str(), method.c_str(),
                  count / n, rmse / n, ate / n, acc / n);
      Json m = Json::object();
      m["landmark_count_error"] = count / n;
      m["position_rmse_m"] = rmse / n;
      m["ate_m"] = ate / n;
      m["association_accuracy"] = acc / n;
      mean[spec.name][method] = m;
    }
  }
  Json per = Json::array();
  for (const Run& r : runs) per.push_back(ToJson(r));
  root["mean"] = mean;
  root["runs"] = per;
  Json scenes = Json::array();
  for (const SceneSpec& s : specs) {
    Json j = Json::object();
    j["name"] = s.name;
    j["objects_per_class"] = s.objects_per_class;
    j["class_correct"] = s.class_correct;
    j["false_positive_rate"] = s.false_positive_rate;
    scenes.push_back(j);
  }
  root["scenes"] = scenes;
  if (!o.json_path.empty()) {
    WriteJsonFile(root, o.json_path);
    std::fprintf(stderr, "[association_world] wrote %s\n", o.json_path.c_str());
  }
  return 0;
}

}  // namespace
}  // namespace rendezvous::bench

int main(int argc, char** argv) {
  try {
    return rendezvous::bench::Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rendezvous_bench_association_world: %s\n", e.what());
    return 1;
  }
}
