#include "cli_args.h"

#include <cmath>
#include <cstdlib>

namespace rendezvous::cli {

Args::Args(int argc, char** argv, int first, const std::set<std::string>& with_value,
           const std::set<std::string>& switches) {
  for (int k = first; k < argc; ++k) {
    std::string a = argv[k];
    if (a.rfind("--", 0) != 0 || a == "--") {
      positional_.push_back(a);
      continue;
    }
    std::string value;
    bool inline_value = false;
    if (auto eq = a.find('='); eq != std::string::npos) {
      value = a.substr(eq + 1);
      a = a.substr(0, eq);
      inline_value = true;
    }
    if (with_value.count(a)) {
      if (!inline_value) {
        if (k + 1 >= argc) throw UsageError(a + " needs a value");
        value = argv[++k];
      }
      values_[a] = value;
    } else if (switches.count(a)) {
      if (inline_value) throw UsageError(a + " takes no value");
      switches_.insert(a);
    } else {
      throw UsageError("unknown option " + a + " (see --help)");
    }
  }
}

std::string Args::Get(const std::string& flag, const std::string& fallback) const {
  auto it = values_.find(flag);
  return it == values_.end() ? fallback : it->second;
}

long Args::GetInt(const std::string& flag, long fallback) const {
  auto it = values_.find(flag);
  if (it == values_.end()) return fallback;
  char* end = nullptr;
  const long v = std::strtol(it->second.c_str(), &end, 10);
  if (it->second.empty() || *end != '\0') {
    throw UsageError(flag + " expects an integer, got '" + it->second + "'");
  }
  return v;
}

double Args::GetDouble(const std::string& flag, double fallback) const {
  auto it = values_.find(flag);
  if (it == values_.end()) return fallback;
  char* end = nullptr;
  const double v = std::strtod(it->second.c_str(), &end);
  if (it->second.empty() || *end != '\0' || !std::isfinite(v)) {
    throw UsageError(flag + " expects a number, got '" + it->second + "'");
  }
  return v;
}

}  // namespace rendezvous::cli
