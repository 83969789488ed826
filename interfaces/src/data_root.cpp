#include "rendezvous/interfaces/data_root.h"

#include <filesystem>

namespace rendezvous {

std::string DataRoot() {
  if (const char* d = std::getenv("RENDEZVOUS_DATA"); d && *d) return d;
  if (const char* d = std::getenv("RENDEZVOUS_DATA_DEFAULT"); d && *d) return d;
  return "../shared/data";
}

std::string DataPath(const std::string& relative) { return DataRoot() + "/" + relative; }

bool DataAvailable(const std::string& relative) {
  return std::filesystem::exists(DataPath(relative));
}

bool UnderCi() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}

}  // namespace rendezvous
