// Benchmark of the robust local-map alignment (Lazaro et al., "Multi-robot SLAM using condensed
// measurements", IROS 2013, Sec. IV-C; optimizer::AlignLocalMaps): two robots meet on one
// corridor, each with a local map of its last N nodes (dead reckoning in its own odometry
// frame), joined by true candidate edges with the GridWorld simulator's measurement noise and a
// fraction of injected wrong ones (random relative poses, wrong node pairings). Each local map
// carries its dead-reckoning covariance, the marginals of a pose graph of its odometry with the
// odometry noise as information relative to its newest node (optimizer::LocalMapFromGraph,
// jointly or per node), so the consistency test accounts for the maps' drift. Over seeds: the
// fraction of wrong candidates rejected, of right ones kept, and the alignment error against the
// truth.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "rendezvous/interfaces/command_line.h"
#include "rendezvous/interfaces/json.h"
#include "rendezvous/interfaces/pose_graph.h"
#include "rendezvous/interfaces/se3.h"
#include "rendezvous/optimizer/local_map_alignment.h"
#include "rendezvous/simulator/grid_world.h"

namespace rendezvous::bench {
namespace {

namespace opt = rendezvous::optimizer;

constexpr const char* kProgram = "rendezvous_bench_alignment";
// Candidate edges join nodes whose true positions are at most this far apart (a scan matcher
// only matches overlapping scans).
constexpr double kCandidateRadiusM = 5.0;

struct BenchOptions {
  std::vector<int> nodes = {10, 20, 40, 80};  ///< local-map sizes, one table row each
  int seeds = 20;
  double wrong_fraction = 0.3;       ///< of all candidates
  double odometry_sigma_t_m = 0.01;  ///< per step, for the local maps' dead reckoning
  double odometry_sigma_r_rad = 0.005;
  double inlier_chi2 = opt::LocalMapAlignmentParams{}.inlier_chi2;
  /// The local maps' dead-reckoning covariance (needs both odometry sigmas > 0): "joint" (the
  /// exact relative uncertainty of two nodes), "marginal" (per node, relative to the newest) or
  /// "none" (the test before it).
  std::string map_covariance = "joint";
  std::string json_path;  ///< empty: no JSON
};

std::optional<int> ParseArgs(int argc, char** argv, BenchOptions* o) {
  CLI::App app("", kProgram);
  const simulator::GridWorldParams grid;
  char about[512];
  std::snprintf(about, sizeof about,
                "Two robots' local maps of N nodes on one corridor, true candidate edges with\n"
                "the GridWorld noise (%g m, %g rad per axis) and injected wrong ones, aligned by\n"
                "AlignLocalMaps (Lazaro et al. IROS 2013, Sec. IV-C) over several seeds.",
                grid.translation_sigma_m, grid.rotation_sigma_rad);
  cli::Describe(&app,
                std::string(kProgram) +
                    " [--nodes 10,20,40,80] [--seeds 20] [--wrong-fraction 0.3] [--json OUT.json]",
                about,
                "The table goes to stdout. Exits 0 after printing the numbers (no thresholds are "
                "asserted), 1 on an error.");
  app.add_option("--nodes", o->nodes, "local-map sizes N, one row each (default 10,20,40,80)")
      ->option_text("N,N,...")
      ->delimiter(',')
      ->check(CLI::Range(2, 100000));
  app.add_option("--seeds", o->seeds, "random scenes per row (default 20)")
      ->option_text("K")
      ->check(CLI::Range(1, 100000));
  app.add_option("--wrong-fraction", o->wrong_fraction,
                 "fraction of the candidates that are wrong (default 0.3)")
      ->option_text("F")
      ->check(CLI::Range(0.0, 0.9));
  app.add_option("--odometry-sigma-t", o->odometry_sigma_t_m,
                 "local maps' odometry noise per step and axis, metres (default 0.01)")
      ->option_text("M")
      ->check(cli::kFinite & CLI::NonNegativeNumber);
  app.add_option("--odometry-sigma-r", o->odometry_sigma_r_rad,
                 "local maps' odometry noise per step and axis, radians (default 0.005)")
      ->option_text("RAD")
      ->check(cli::kFinite & CLI::NonNegativeNumber);
  app.add_option("--inlier-chi2", o->inlier_chi2,
                 "LocalMapAlignmentParams::inlier_chi2 (default 16.81)")
      ->option_text("X")
      ->check(cli::kFinite & CLI::PositiveNumber);
  app.add_option("--map-covariance", o->map_covariance,
                 "the local maps' dead-reckoning covariance: joint, marginal (per node) or none "
                 "(default joint)")
      ->option_text("joint|marginal|none")
      ->check(CLI::IsMember({"joint", "marginal", "none"}));
  app.add_option("--json", o->json_path, "also write the table and every run as JSON")
      ->option_text("OUT.json");
  return cli::Parse(app, argc, argv);
}

bool UsesMapCovariance(const BenchOptions& o) {
  return o.map_covariance != "none" && o.odometry_sigma_t_m > 0 && o.odometry_sigma_r_rad > 0;
}

Vector6 Gaussian6(std::mt19937_64& rng, double sigma_t, double sigma_r) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vector6 v;
  for (int i = 0; i < 6; ++i) v(i) = n(rng) * (i < 3 ? sigma_t : sigma_r);
  return v;
}

struct Scene {
  opt::LocalMap a, b;
  Pose3 T_a_b;  ///< truth
  std::vector<opt::CandidateEdge> candidates;
  std::vector<bool> right;
};

// Robot A walks a corridor of unit steps; robot B comes back along it, 0.5 to 1.5 m to the side.
// Each local map is dead reckoning from its first node in the robot's odometry frame.
Scene MakeScene(uint64_t seed, int n, const BenchOptions& o) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> turn(0.0, 0.3), tilt(0.0, 0.01);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Pose3> world_a{Pose3()};
  for (int i = 1; i < n; ++i) {
    const Vector6 step =
        (Vector6() << 1.0, 0, tilt(rng), tilt(rng), tilt(rng), turn(rng)).finished();
    world_a.push_back(world_a.back() * se3::Exp(step));
  }
  std::vector<Pose3> world_b;
  for (int j = 0; j < n; ++j) {
    const double side = 1.0 + 0.5 * std::sin(0.4 * j);
    world_b.push_back(world_a[n - 1 - j] *
                      Pose3::FromPlanar(0.3 * u(rng), side, M_PI + 0.2 * u(rng)));
  }
  const Pose3 T_world_oa = Pose3::FromPlanar(20 * u(rng), 20 * u(rng), M_PI * u(rng));
  const Pose3 T_world_ob = Pose3::FromPlanar(20 * u(rng), 20 * u(rng), M_PI * u(rng));
  Scene s;
  s.T_a_b = T_world_oa.Inverse() * T_world_ob;
  // The odometry as a pose graph (its estimate is the dead reckoning itself), whose marginals
  // relative to the newest node are the local map's covariances.
  Matrix6 odometry_information = Matrix6::Zero();
  if (UsesMapCovariance(o)) {
    odometry_information.diagonal()
        << Eigen::Vector3d::Constant(1 / (o.odometry_sigma_t_m * o.odometry_sigma_t_m)),
        Eigen::Vector3d::Constant(1 / (o.odometry_sigma_r_rad * o.odometry_sigma_r_rad));
  }
  auto dead_reckoning = [&](const std::vector<Pose3>& world, const Pose3& T_world_odom,
                            uint32_t robot, uint64_t first_index, opt::LocalMap* map) {
    PoseGraph graph;
    std::vector<Key> keys;
    Pose3 x = T_world_odom.Inverse() * world[0];
    for (size_t k = 0; k < world.size(); ++k) {
      keys.push_back(Key::Pose(robot, first_index + k));
      Pose3 odometry;
      if (k > 0) {
        odometry = (world[k - 1].Inverse() * world[k]) *
                   se3::Exp(Gaussian6(rng, o.odometry_sigma_t_m, o.odometry_sigma_r_rad));
        x = x * odometry;
      }
      graph.AddVariable(keys.back(), x);
      if (k > 0) {
        RelativePoseFactor f;
        f.from = keys[k - 1];
        f.to = keys[k];
        f.T_from_to = odometry;
        f.information = odometry_information;
        graph.AddFactor(f);
      }
      map->nodes.push_back({first_index + k, x});
    }
    if (UsesMapCovariance(o))
      *map = opt::LocalMapFromGraph(graph, graph.estimates(), keys, keys.back(),
                                    o.map_covariance == "joint");
  };
  dead_reckoning(world_a, T_world_oa, 0, 1000, &s.a);
  dead_reckoning(world_b, T_world_ob, 1, 2000, &s.b);

  // True candidates: node pairs within kCandidateRadiusM, at most n of them, measured with the
  // GridWorld's loop-closure noise and its information.
  const simulator::GridWorldParams grid;
  const double st = grid.translation_sigma_m, sr = grid.rotation_sigma_rad;
  Matrix6 information = Matrix6::Zero();
  information.diagonal() << Eigen::Vector3d::Constant(1 / (st * st)),
      Eigen::Vector3d::Constant(1 / (sr * sr));
  std::vector<std::pair<int, int>> near;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if ((world_a[i].t - world_b[j].t).norm() <= kCandidateRadiusM) near.push_back({i, j});
    }
  }
  std::shuffle(near.begin(), near.end(), rng);
  if (static_cast<int>(near.size()) > n) near.resize(n);
  auto truth = [&](int i, int j) { return world_a[i].Inverse() * world_b[j]; };
  std::vector<std::pair<opt::CandidateEdge, bool>> all;
  auto add = [&](int i, int j, const Pose3& z, bool right) {
    all.push_back({{s.a.nodes[i].index, s.b.nodes[j].index, z, information}, right});
  };
  for (const auto& [i, j] : near) add(i, j, truth(i, j) * se3::Exp(Gaussian6(rng, st, sr)), true);
  const int wrong = static_cast<int>(
      std::lround(o.wrong_fraction / (1.0 - o.wrong_fraction) * static_cast<double>(near.size())));
  std::uniform_int_distribution<size_t> pick(0, near.empty() ? 0 : near.size() - 1);
  std::uniform_int_distribution<int> node(0, n - 1);
  for (int k = 0; k < wrong && !near.empty(); ++k) {
    const auto [i, j] = near[pick(rng)];
    if (k % 2 == 0) {
      // A false match: some pose within the candidate radius, any heading.
      const double r = kCandidateRadiusM / std::sqrt(2.0);
      add(i, j,
          se3::Exp((Vector6() << r * u(rng), r * u(rng), 0.3 * u(rng), 0.05 * u(rng), 0.05 * u(rng),
                    M_PI * u(rng))
                       .finished()),
          false);
    } else {
      // The right measurement attached to another node of B (a wrong data association).
      int other = node(rng);
      while (other == j) other = node(rng);
      add(i, other, truth(i, j) * se3::Exp(Gaussian6(rng, st, sr)), false);
    }
  }
  std::shuffle(all.begin(), all.end(), rng);
  for (const auto& [edge, right] : all) {
    s.candidates.push_back(edge);
    s.right.push_back(right);
  }
  return s;
}

struct Run {
  uint64_t seed = 0;
  int right = 0, right_kept = 0, wrong = 0, wrong_rejected = 0;
  std::string termination;
  // When aligned: T_a_b against the truth (translation at B's odometry origin, which may lie far
  // from the maps) and the mean displacement of B's local-map nodes between the two.
  double error_t_m = NAN, error_r_deg = NAN, error_map_m = NAN;
};

struct Row {
  int nodes = 0;
  std::vector<Run> runs;
  int Aligned() const {
    return static_cast<int>(std::count_if(runs.begin(), runs.end(),
                                          [](const Run& r) { return std::isfinite(r.error_t_m); }));
  }
  double Fraction(int Run::*part, int Run::*whole) const {
    int p = 0, w = 0;
    for (const auto& r : runs) {
      p += r.*part;
      w += r.*whole;
    }
    return w > 0 ? static_cast<double>(p) / w : NAN;
  }
  double MeanOf(double Run::*field) const {
    double sum = 0;
    int k = 0;
    for (const auto& r : runs) {
      if (!std::isfinite(r.*field)) continue;
      sum += r.*field;
      ++k;
    }
    return k > 0 ? sum / k : NAN;
  }
  double MaxOf(double Run::*field) const {
    double m = NAN;
    for (const auto& r : runs) {
      if (std::isfinite(r.*field)) m = std::isfinite(m) ? std::max(m, r.*field) : r.*field;
    }
    return m;
  }
};

Run AlignScene(uint64_t seed, int n, const BenchOptions& o) {
  const Scene s = MakeScene(seed, n, o);
  opt::LocalMapAlignmentParams params;
  params.inlier_chi2 = o.inlier_chi2;
  const opt::LocalMapAlignment m = opt::AlignLocalMaps(s.a, s.b, s.candidates, params);
  Run run;
  run.seed = seed;
  run.termination = opt::ToString(m.termination);
  std::vector<bool> inlier(s.candidates.size(), false);
  for (size_t k : m.inliers) inlier[k] = true;
  for (size_t k = 0; k < s.candidates.size(); ++k) {
    if (s.right[k]) {
      ++run.right;
      run.right_kept += inlier[k];
    } else {
      ++run.wrong;
      run.wrong_rejected += !inlier[k];
    }
  }
  if (m.termination == opt::LocalMapAlignmentTermination::kAligned) {
    run.error_t_m = (m.T_a_b.t - s.T_a_b.t).norm();
    run.error_r_deg = so3::Log(m.T_a_b.R.transpose() * s.T_a_b.R).norm() * 180.0 / M_PI;
    double sum = 0.0;
    for (const auto& node : s.b.nodes) {
      sum += (m.T_a_b * node.T_odom_node.t - s.T_a_b * node.T_odom_node.t).norm();
    }
    run.error_map_m = sum / static_cast<double>(s.b.nodes.size());
  }
  return run;
}

Json NumberOrNull(double x) { return std::isfinite(x) ? Json(x) : Json(); }

int Main(int argc, char** argv) {
  BenchOptions o;
  if (const auto code = ParseArgs(argc, argv, &o)) return *code;
  const simulator::GridWorldParams grid;
  std::vector<Row> rows;
  for (int n : o.nodes) {
    Row row;
    row.nodes = n;
    for (int k = 0; k < o.seeds; ++k) row.runs.push_back(AlignScene(1 + k, n, o));
    rows.push_back(std::move(row));
  }

  std::printf(
      "Local-map alignment (AlignLocalMaps, inlier_chi2 %g), %d seeds per row, %.0f %% "
      "wrong candidates,\ncandidate noise %g m / %g rad, local-map odometry noise %g m / "
      "%g rad per step,\nlocal maps' dead-reckoning covariance: %s\n\n",
      o.inlier_chi2, o.seeds, 100 * o.wrong_fraction, grid.translation_sigma_m,
      grid.rotation_sigma_rad, o.odometry_sigma_t_m, o.odometry_sigma_r_rad,
      UsesMapCovariance(o) ? o.map_covariance.c_str() : "none");
  std::printf(
      "T_a_b error: translation at B's odometry origin and rotation; map error: mean\n"
      "displacement of B's local-map nodes between the estimated and the true T_a_b.\n\n");
  std::printf("%6s %8s %6s %6s %9s %10s %15s %15s %15s\n", "nodes", "aligned", "right", "wrong",
              "wrong rej", "right kept", "T_a_b err", "T_a_b err", "map err");
  std::printf("%6s %8s %6s %6s %9s %10s %15s %15s %15s\n", "", "", "", "", "%", "%", "m mean/max",
              "deg mean/max", "m mean/max");
  Json json_rows = Json::array();
  for (const auto& row : rows) {
    int right = 0, wrong = 0;
    for (const auto& r : row.runs) {
      right += r.right;
      wrong += r.wrong;
    }
    const double wrong_rejected = row.Fraction(&Run::wrong_rejected, &Run::wrong);
    const double right_kept = row.Fraction(&Run::right_kept, &Run::right);
    std::printf("%6d %4d/%-3zu %6d %6d %9.1f %10.1f %7.3f/%-7.3f %7.2f/%-7.2f %7.3f/%.3f\n",
                row.nodes, row.Aligned(), row.runs.size(), right, wrong, 100 * wrong_rejected,
                100 * right_kept, row.MeanOf(&Run::error_t_m), row.MaxOf(&Run::error_t_m),
                row.MeanOf(&Run::error_r_deg), row.MaxOf(&Run::error_r_deg),
                row.MeanOf(&Run::error_map_m), row.MaxOf(&Run::error_map_m));
    Json j = Json::object();
    j["nodes"] = row.nodes;
    j["aligned"] = row.Aligned();
    j["runs"] = row.runs.size();
    j["right_candidates"] = right;
    j["wrong_candidates"] = wrong;
    j["wrong_rejected_fraction"] = NumberOrNull(wrong_rejected);
    j["right_kept_fraction"] = NumberOrNull(right_kept);
    j["error_t_m_mean"] = NumberOrNull(row.MeanOf(&Run::error_t_m));
    j["error_t_m_max"] = NumberOrNull(row.MaxOf(&Run::error_t_m));
    j["error_r_deg_mean"] = NumberOrNull(row.MeanOf(&Run::error_r_deg));
    j["error_r_deg_max"] = NumberOrNull(row.MaxOf(&Run::error_r_deg));
    j["error_map_m_mean"] = NumberOrNull(row.MeanOf(&Run::error_map_m));
    j["error_map_m_max"] = NumberOrNull(row.MaxOf(&Run::error_map_m));
    Json per_seed = Json::array();
    for (const auto& r : row.runs) {
      Json x = Json::object();
      x["seed"] = r.seed;
      x["termination"] = r.termination;
      x["right"] = r.right;
      x["right_kept"] = r.right_kept;
      x["wrong"] = r.wrong;
      x["wrong_rejected"] = r.wrong_rejected;
      x["error_t_m"] = NumberOrNull(r.error_t_m);
      x["error_r_deg"] = NumberOrNull(r.error_r_deg);
      x["error_map_m"] = NumberOrNull(r.error_map_m);
      per_seed.push_back(x);
    }
    j["per_seed"] = per_seed;
    json_rows.push_back(j);
  }
  if (!o.json_path.empty()) {
    Json root = Json::object();
    root["benchmark"] = kProgram;
    root["method"] = "Lazaro et al. IROS 2013 Sec. IV-C (optimizer::AlignLocalMaps)";
    root["seeds"] = o.seeds;
    root["wrong_fraction"] = o.wrong_fraction;
    root["inlier_chi2"] = o.inlier_chi2;
    root["candidate_sigma_t_m"] = grid.translation_sigma_m;
    root["candidate_sigma_r_rad"] = grid.rotation_sigma_rad;
    root["odometry_sigma_t_m"] = o.odometry_sigma_t_m;
    root["odometry_sigma_r_rad"] = o.odometry_sigma_r_rad;
    root["map_covariance"] = UsesMapCovariance(o) ? o.map_covariance : "none";
    root["rows"] = json_rows;
    WriteJsonFile(root, o.json_path);
    std::fprintf(stderr, "[alignment] wrote %s\n", o.json_path.c_str());
  }
  return 0;
}

}  // namespace
}  // namespace rendezvous::bench

int main(int argc, char** argv) {
  try {
    return rendezvous::bench::Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rendezvous_bench_alignment: %s\n", e.what());
    return 1;
  }
}
