// What the text readers (g2o, Kimera-Multi csv, trajectories) share: where a value came from,
// so that every error is a ParseError naming the file and line; the quaternion norm they accept;
// and the test that tells a factor repeated in two robots' files from two measurements.
#pragma once

#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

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

/// Splits on spaces, tabs and '\r' (Windows line endings) without allocating per token.
inline void SplitFields(std::string_view line, std::vector<std::string_view>* fields) {
  fields->clear();
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) fields->push_back(line.substr(start, i - start));
  }
}

inline std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  SplitFields(line, &fields);
  return fields;
}

/// A finite decimal number filling all of `s`; anything else fails at `where`.
inline double ParseDouble(std::string_view s, const Where& where) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size())
    where.Fail("bad number '" + std::string(s) + "'");
  if (!std::isfinite(v)) where.Fail("non-finite value '" + std::string(s) + "'");
  return v;
}

/// `f` is a record's tag and `values` values; a short or long line fails at `w`.
inline void ExpectFieldCount(const std::vector<std::string_view>& f, size_t values,
                             const Where& w) {
  if (f.size() - 1 == values) return;
  w.Fail(std::string(f.size() - 1 < values ? "short line: " : "too many values: ") +
         std::string(f[0]) + " needs " + std::to_string(values) + " values, got " +
         std::to_string(f.size() - 1));
}

/// The same measurement: both robots' files list an inter-robot factor once each.
inline bool SameMeasurement(const RelativePoseFactor& a, const RelativePoseFactor& b) {
  return a.from == b.from && a.to == b.to && a.T_from_to.R == b.T_from_to.R &&
         a.T_from_to.t == b.T_from_to.t && a.information == b.information;
}

}  // namespace rendezvous::text
