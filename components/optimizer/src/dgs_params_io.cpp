#include <sstream>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/optimizer/dgs.h"

namespace rendezvous::optimizer {

std::set<std::string> DgsParamKeys() {
  return {"jacobi",
          "sor_gamma",
          "flagged_init",
          "rotation_tolerance",
          "pose_tolerance",
          "max_iterations",
          "pose_passes",
          "refine",
          "refine_relative_tolerance",
          "max_refine_steps",
          "refine_inner_tolerance",
          "max_inner_iterations"};
}

DgsParams ReadDgsParams(const ParamNode& n) {
  DgsParams p;
  p.order = n.GetBool("jacobi", false) ? DgsOrder::kJacobi : DgsOrder::kGaussSeidel;
  p.sor_gamma = n.GetDouble("sor_gamma", p.sor_gamma);
  p.flagged_init = n.GetBool("flagged_init", p.flagged_init);
  p.rotation_tolerance = n.GetDouble("rotation_tolerance", p.rotation_tolerance);
  p.pose_tolerance = n.GetDouble("pose_tolerance", p.pose_tolerance);
  p.max_iterations = static_cast<int>(n.GetInt("max_iterations", p.max_iterations));
  p.pose_passes = static_cast<int>(n.GetInt("pose_passes", p.pose_passes));
  p.refine = n.GetBool("refine", p.refine);
  p.refine_relative_tolerance =
      n.GetDouble("refine_relative_tolerance", p.refine_relative_tolerance);
  p.max_refine_steps = static_cast<int>(n.GetInt("max_refine_steps", p.max_refine_steps));
  p.refine_inner_tolerance = n.GetDouble("refine_inner_tolerance", p.refine_inner_tolerance);
  p.max_inner_iterations =
      static_cast<int>(n.GetInt("max_inner_iterations", p.max_inner_iterations));
  std::string why;
  if (!p.IsValid(&why)) {
    // IsValid names the field first: "sor_gamma must be in (0, 2)".
    throw ConfigError(n.Where(why.substr(0, why.find(' '))), why);
  }
  return p;
}

std::string DgsParamsYaml(const DgsParams& p, const std::string& indent) {
  std::ostringstream y;
  y.precision(17);
  y << indent << "jacobi: " << (p.order == DgsOrder::kJacobi ? "true" : "false") << "\n"
    << indent << "sor_gamma: " << p.sor_gamma << "\n"
    << indent << "flagged_init: " << (p.flagged_init ? "true" : "false") << "\n"
    << indent << "rotation_tolerance: " << p.rotation_tolerance << "\n"
    << indent << "pose_tolerance: " << p.pose_tolerance << "\n"
    << indent << "max_iterations: " << p.max_iterations << "\n"
    << indent << "pose_passes: " << p.pose_passes << "\n"
    << indent << "refine: " << (p.refine ? "true" : "false") << "\n"
    << indent << "refine_relative_tolerance: " << p.refine_relative_tolerance << "\n"
    << indent << "max_refine_steps: " << p.max_refine_steps << "\n"
    << indent << "refine_inner_tolerance: " << p.refine_inner_tolerance << "\n"
    << indent << "max_inner_iterations: " << p.max_inner_iterations << "\n";
  return y.str();
}

}  // namespace rendezvous::optimizer
