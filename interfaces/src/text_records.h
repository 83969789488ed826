// What the text readers (g2o, Kimera-Multi csv, trajectories) share: where a value came from,
// so that every error is a ParseError naming the file and line; the quaternion norm they accept;
// and the test that tells a factor repeated in two robots' files from two measurements.
#pragma once

#include <string>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/pose_graph.h"

namespace rendezvous::text {

/// |1 - |q|| above this is an error (files carry 9 or more significant digits).
constexpr double kQuaternionNormTolerance = 1e-3;

/// The file (or stream name) and 1-based line of the record being read.
struct Where {
  const std::string& file;
  int line;
  [[noreturn]] void Fail(const std::string& reason) const { throw ParseError(file, line, reason); }
};

[[noreturn]] inline void Fail(const Where& where, const std::string& reason) { where.Fail(reason); }

/// The same measurement: both robots' files list an inter-robot factor once each.
inline bool SameMeasurement(const RelativePoseFactor& a, const RelativePoseFactor& b) {
  return a.from == b.from && a.to == b.to && a.T_from_to.R == b.T_from_to.R &&
         a.T_from_to.t == b.T_from_to.t && a.information == b.information;
}

}  // namespace rendezvous::text
