#include "bench_common.h"

#include <cstdlib>

#include "rendezvous/interfaces/data_root.h"

#ifndef RENDEZVOUS_DEFAULT_DATA
#define RENDEZVOUS_DEFAULT_DATA "../shared/data"
#endif

namespace rendezvous::bench {

double Seconds(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string ResolveDataRoot(const std::string& override_root) {
  if (!override_root.empty()) return override_root;
  const char* env = std::getenv("RENDEZVOUS_DATA");
  const char* env_default = std::getenv("RENDEZVOUS_DATA_DEFAULT");
  if ((env && *env) || (env_default && *env_default)) return DataRoot();
  return RENDEZVOUS_DEFAULT_DATA;
}

const std::map<std::string, double>& CertifiedOptima() {
  static const std::map<std::string, double> optima = {
      {"tinyGrid3D", 18.51936646}, {"smallGrid3D", 1025.398056},    {"sphere2500", 1687.005822},
      {"torus3D", 24227.04558},    {"parking-garage", 1.262525713}, {"cubicle", 717.1259948},
      {"CSAIL", 31.70371599},      {"intel", 52.34822759},          {"MIT", 61.15411609},
      {"manhattan", 6431.39139},   {"kitti_00", 125.6935145},       {"city10000", 638.6246219},
  };
  return optima;
}

double RelativeGap(double cost, double f_star) { return (cost - f_star) / f_star; }

}  // namespace rendezvous::bench
