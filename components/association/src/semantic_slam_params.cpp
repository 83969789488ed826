#include <cmath>
#include <string>

#include "rendezvous/association/semantic_slam.h"
#include "rendezvous/interfaces/errors.h"

namespace rendezvous::association {

std::string ToString(Method method) { return method == Method::kEm ? "em" : "hard"; }

Method MethodFromString(const std::string& text, const std::string& field) {
  if (text == "em") return Method::kEm;
  if (text == "hard") return Method::kHard;
  throw ConfigError(field, "must be em or hard, got '" + text + "'");
}

bool SemanticSlamParams::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why != nullptr) *why = m;
    return false;
  };
  auto positive = [](double x) { return x > 0 && std::isfinite(x); };
  std::string inner;
  if (!e_step.IsValid(&inner)) return fail("e_step." + inner);
  if (!positive(box_sigma_fraction)) return fail("box_sigma_fraction: must be > 0");
  if (!(min_box_sigma_px >= 0) || !std::isfinite(min_box_sigma_px)) {
    return fail("min_box_sigma_px: must be >= 0");
  }
  if (!(truncated_box_sigma_fraction >= 0) || !std::isfinite(truncated_box_sigma_fraction)) {
    return fail("truncated_box_sigma_fraction: must be >= 0");
  }
  if (!(visibility_margin_fraction >= 0) || !std::isfinite(visibility_margin_fraction)) {
    return fail("visibility_margin_fraction: must be >= 0");
  }
  if (!(landmark_sigma_m >= 0) || !std::isfinite(landmark_sigma_m)) {
    return fail("landmark_sigma_m: must be >= 0");
  }
  if (!(merge_distance_m >= 0) || !std::isfinite(merge_distance_m)) {
    return fail("merge_distance_m: must be >= 0");
  }
  for (double d : class_min_separation_m) {
    if (!(d >= 0) || !std::isfinite(d)) return fail("class_min_separation_m: must be >= 0 each");
  }
  if (!positive(depth_gate_chi2)) return fail("depth_gate_chi2: must be > 0");
  if (!positive(default_depth_m)) return fail("default_depth_m: must be > 0");
  if (!(new_landmark_probability > 0 && new_landmark_probability <= 1)) {
    return fail("new_landmark_probability: must be in (0, 1]");
  }
  if (max_em_iterations < 1) return fail("max_em_iterations: must be >= 1");
  if (!positive(weight_tolerance)) return fail("weight_tolerance: must be > 0");
  if (!positive(state_tolerance_m)) return fail("state_tolerance_m: must be > 0");
  if (max_solver_iterations < 1) return fail("max_solver_iterations: must be >= 1");
  if (!(min_weight >= 0 && min_weight < 1)) return fail("min_weight: must be in [0, 1)");
  if (!(min_landmark_support >= 0) || !std::isfinite(min_landmark_support)) {
    return fail("min_landmark_support: must be >= 0");
  }
  if (!positive(landmark_prior_sigma_m)) return fail("landmark_prior_sigma_m: must be > 0");
  if (!positive(planar_height_sigma_m)) return fail("planar_height_sigma_m: must be > 0");
  if (!positive(first_pose_sigma)) return fail("first_pose_sigma: must be > 0");
  return true;
}

SemanticSlamParams SemanticSlamParams::FromParams(const ParamNode& n) {
  n.RequireOnlyKeys({"method",
                     "e_step",
                     "box_sigma_fraction",
                     "min_box_sigma_px",
                     "truncated_box_sigma_fraction",
                     "visibility_margin_fraction",
                     "visibility_margin_fraction",
                     "landmark_sigma_m",
                     "merge_distance_m",
                     "class_min_separation_m",
                     "depth_gate_chi2",
                     "default_depth_m",
                     "new_landmark_probability",
                     "max_em_iterations",
                     "weight_tolerance",
                     "state_tolerance_m",
                     "max_solver_iterations",
                     "min_weight",
                     "min_landmark_support",
                     "landmark_prior_sigma_m",
                     "planar_height_sigma_m",
                     "first_pose_sigma"});
  SemanticSlamParams p;
  p.method = MethodFromString(n.GetString("method", ToString(p.method)), n.Where("method"));
  p.e_step = EStepParams::FromParams(n.Section("e_step"));
  p.box_sigma_fraction = n.GetDouble("box_sigma_fraction", p.box_sigma_fraction);
  p.min_box_sigma_px = n.GetDouble("min_box_sigma_px", p.min_box_sigma_px);
  p.truncated_box_sigma_fraction =
      n.GetDouble("truncated_box_sigma_fraction", p.truncated_box_sigma_fraction);
  p.visibility_margin_fraction =
      n.GetDouble("visibility_margin_fraction", p.visibility_margin_fraction);
  p.landmark_sigma_m = n.GetDouble("landmark_sigma_m", p.landmark_sigma_m);
  p.merge_distance_m = n.GetDouble("merge_distance_m", p.merge_distance_m);
  p.class_min_separation_m = n.GetDoubleList("class_min_separation_m", p.class_min_separation_m);
  p.depth_gate_chi2 = n.GetDouble("depth_gate_chi2", p.depth_gate_chi2);
  p.default_depth_m = n.GetDouble("default_depth_m", p.default_depth_m);
  p.new_landmark_probability = n.GetDouble("new_landmark_probability", p.new_landmark_probability);
  p.max_em_iterations = static_cast<int>(n.GetInt("max_em_iterations", p.max_em_iterations));
  p.weight_tolerance = n.GetDouble("weight_tolerance", p.weight_tolerance);
  p.state_tolerance_m = n.GetDouble("state_tolerance_m", p.state_tolerance_m);
  p.max_solver_iterations =
      static_cast<int>(n.GetInt("max_solver_iterations", p.max_solver_iterations));
  p.min_weight = n.GetDouble("min_weight", p.min_weight);
  p.min_landmark_support = n.GetDouble("min_landmark_support", p.min_landmark_support);
  p.landmark_prior_sigma_m = n.GetDouble("landmark_prior_sigma_m", p.landmark_prior_sigma_m);
  p.planar_height_sigma_m = n.GetDouble("planar_height_sigma_m", p.planar_height_sigma_m);
  p.first_pose_sigma = n.GetDouble("first_pose_sigma", p.first_pose_sigma);
  std::string why;
  if (!p.IsValid(&why)) {
    const std::string field = why.substr(0, why.find(':'));
    throw ConfigError(n.Where(field), why.substr(why.find(':') + 2));
  }
  return p;
}

}  // namespace rendezvous::association
