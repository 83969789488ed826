// Helpers shared by the benchmark executables: data-root resolution, certified optima, timing,
// command-line lists. Benchmarks only; nothing else links this.
#pragma once

#include <chrono>
#include <map>
#include <string>
#include <vector>

namespace rendezvous::bench {

using Clock = std::chrono::steady_clock;

/// Seconds since `start`.
double Seconds(Clock::time_point start);

/// `override_root` if given, else $RENDEZVOUS_DATA / $RENDEZVOUS_DATA_DEFAULT (DataRoot()), else
/// the build's default (RENDEZVOUS_DEFAULT_DATA, the shared data next to the project).
std::string ResolveDataRoot(const std::string& override_root);

/// Certified optima F* of the SE-Sync objective for the single-robot pose graphs, by file stem
/// (../shared/data/README.md, pose_graphs).
const std::map<std::string, double>& CertifiedOptima();

/// (cost - f_star) / f_star.
double RelativeGap(double cost, double f_star);

}  // namespace rendezvous::bench
