// What the association benchmarks share: one method's solver statistics and their JSON, and a
// run of SemanticSlam over a keyframe sequence with windowed solves and progress on stderr.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "rendezvous/association/semantic_slam.h"
#include "rendezvous/interfaces/json.h"

namespace rendezvous::bench {

/// Solver statistics of one method on one sequence.
struct SolveStats {
  std::string method;  ///< "em" or "hard"
  int em_iterations = 0;
  bool converged = false;
  int e_steps = 0;
  int approximate_e_steps = 0;
  double seconds = 0.0;
};

inline SolveStats StatsOf(association::Method method, const association::SemanticSlamResults& r,
                          double seconds) {
  SolveStats s;
  s.method = association::ToString(method);
  s.em_iterations = r.em_iterations;
  s.converged = r.converged;
  s.e_steps = r.e_steps;
  s.approximate_e_steps = r.approximate_e_steps;
  s.seconds = seconds;
  return s;
}

/// Adds the statistics' fields to `j`.
inline void AddStatsJson(const SolveStats& s, Json* j) {
  (*j)["method"] = s.method;
  (*j)["em_iterations"] = s.em_iterations;
  (*j)["converged"] = s.converged;
  (*j)["e_steps"] = s.e_steps;
  (*j)["approximate_e_steps"] = s.approximate_e_steps;
  (*j)["seconds"] = s.seconds;
}

/// One keyframe as SemanticSlam::AddKeyframe takes it.
struct KeyframeInput {
  Pose3 T_prev_this;  ///< odometry from the previous keyframe (ignored for the first)
  Matrix6 information = Matrix6::Identity();
  std::vector<association::Detection> detections;
};

/// Adds every keyframe, Solve(window) after every `solve_every`-th, a full Solve() at the end;
/// prints progress to stderr as "[label] method keyframe k/n (s)" every `progress_every`.
inline association::SemanticSlamResults RunKeyframes(
    const CameraInfo& camera, const association::DetectorModel& model,
    const association::SemanticSlamParams& params, const Pose3& T_world_first,
    const std::vector<KeyframeInput>& keyframes, int solve_every, size_t window,
    const std::string& label, int progress_every, SolveStats* stats) {
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  association::SemanticSlam slam(camera, model, params, T_world_first);
  for (size_t t = 0; t < keyframes.size(); ++t) {
    slam.AddKeyframe(keyframes[t].T_prev_this, keyframes[t].information, keyframes[t].detections);
    if (solve_every > 0 && (t + 1) % static_cast<size_t>(solve_every) == 0) slam.Solve(window);
    if (progress_every > 0 && (t + 1) % static_cast<size_t>(progress_every) == 0) {
      std::fprintf(stderr, "[%s] %s keyframe %zu/%zu, %zu landmarks (%.1f s)\n", label.c_str(),
                   association::ToString(params.method).c_str(), t + 1, keyframes.size(),
                   slam.num_landmarks(), elapsed());
    }
  }
  association::SemanticSlamResults r = slam.Solve();
  if (stats != nullptr) *stats = StatsOf(params.method, r, elapsed());
  return r;
}

}  // namespace rendezvous::bench
