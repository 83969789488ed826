#include <string>

#include "rendezvous/eval/metrics.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/se3.h"

namespace rendezvous::eval {

std::string ToString(TrajectoryAlignment alignment) {
  switch (alignment) {
    case TrajectoryAlignment::kNone:
      return "none";
    case TrajectoryAlignment::kSe3:
      return "se3";
    case TrajectoryAlignment::kSim3:
      return "sim3";
  }
  return "unknown";
}

TrajectoryAlignment TrajectoryAlignmentFromString(const std::string& text,
                                                  const std::string& field) {
  if (text == "none") return TrajectoryAlignment::kNone;
  if (text == "se3") return TrajectoryAlignment::kSe3;
  if (text == "sim3") return TrajectoryAlignment::kSim3;
  throw ConfigError(field, "unknown alignment '" + text + "' (expected none, se3 or sim3)");
}

Sim3 AlignPositions(const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& to, bool with_scale) {
  const se3::RigidFit fit = se3::FitRigid(from, to, with_scale);
  if (!fit.unique) {
    throw ProblemError("trajectory alignment: " + std::to_string(from.cols()) +
                       " positions are collinear or coincident, so the rotation is not unique");
  }
  Sim3 S;
  S.R = fit.T_q_p.R;
  S.t = fit.T_q_p.t;
  S.s = fit.scale;
  return S;
}

}  // namespace rendezvous::eval
