#include "dgs_conversions.h"

#include <cmath>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::optimizer {

msg::dds_::DgsIterate_ ToIdl(const SeparatorMessage& m) {
  msg::dds_::DgsIterate_ out;
  out.robot_id(m.from_robot);
  out.to_robot(m.to_robot);
  out.stage(static_cast<uint8_t>(m.stage));
  out.iteration(m.iteration);
  out.initialized(m.initialized);
  out.converged(m.converged);
  out.indices(m.indices);
  out.values(m.values);
  return out;
}

SeparatorMessage FromIdl(const msg::dds_::DgsIterate_& m) {
  const std::string from = "DgsIterate_ from robot " + std::to_string(m.robot_id()) + ": ";
  if (m.stage() > static_cast<uint8_t>(DgsStage::kRefine)) {
    throw Error(from + "unknown stage " + std::to_string(m.stage()));
  }
  // Rotation rows (9), tangent vectors (6), or, in a warm start's waves, whole poses (12).
  const size_t per = m.stage() == 0 ? 9 : 6;
  const bool poses = m.stage() == static_cast<uint8_t>(DgsStage::kRefine) &&
                     m.values().size() == 12 * m.indices().size();
  if (m.values().size() != per * m.indices().size() && !poses) {
    throw Error(from + std::to_string(m.values().size()) + " values for " +
                std::to_string(m.indices().size()) + " poses (expected " + std::to_string(per) +
                " each)");
  }
  for (double v : m.values()) {
    if (!std::isfinite(v)) throw Error(from + "non-finite value");
  }
  SeparatorMessage out;
  out.from_robot = m.robot_id();
  out.to_robot = m.to_robot();
  out.stage = static_cast<DgsStage>(m.stage());
  out.iteration = m.iteration();
  out.initialized = m.initialized();
  out.converged = m.converged();
  out.indices = m.indices();
  out.values = m.values();
  return out;
}

msg::dds_::DgsStatus_ ToIdl(const DgsStatusMessage& m) {
  msg::dds_::DgsStatus_ out;
  out.robot_id(m.robot);
  out.stage(static_cast<uint8_t>(m.stage));
  out.round(m.round);
  out.converged(m.converged);
  out.change(m.change);
  out.values(m.values);
  return out;
}

DgsStatusMessage FromIdl(const msg::dds_::DgsStatus_& m) {
  if (m.stage() > static_cast<uint8_t>(DgsStage::kRefine)) {
    throw Error("DgsStatus_ from robot " + std::to_string(m.robot_id()) + ": unknown stage " +
                std::to_string(m.stage()));
  }
  const std::string from = "DgsStatus_ from robot " + std::to_string(m.robot_id()) + ": ";
  if (!std::isfinite(m.change())) throw Error(from + "non-finite change");
  for (double v : m.values()) {
    if (!std::isfinite(v)) throw Error(from + "non-finite value");
  }
  if (!m.values().empty() && m.stage() != static_cast<uint8_t>(DgsStage::kRefine)) {
    throw Error(from + "values in a " + ToString(static_cast<DgsStage>(m.stage())) +
                " status (only refinement sends them)");
  }
  DgsStatusMessage out;
  out.robot = m.robot_id();
  out.stage = static_cast<DgsStage>(m.stage());
  out.round = m.round();
  out.converged = m.converged();
  out.change = m.change();
  out.values = m.values();
  return out;
}

}  // namespace rendezvous::optimizer
