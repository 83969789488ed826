// Small command-line parser for the rendezvous subcommands: positional arguments, --flag VALUE
// and boolean --switch; unknown flags are errors that name the flag.
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::cli {

class UsageError : public Error {
 public:
  using Error::Error;
};

class Args {
 public:
  /// `with_value`: flags that take a value; `switches`: flags that do not.
  Args(int argc, char** argv, int first, const std::set<std::string>& with_value,
       const std::set<std::string>& switches);

  bool Has(const std::string& flag) const { return values_.count(flag) || switches_.count(flag); }
  std::string Get(const std::string& flag, const std::string& fallback) const;
  /// Parses an integer/double value; throws UsageError naming the flag.
  long GetInt(const std::string& flag, long fallback) const;
  double GetDouble(const std::string& flag, double fallback) const;
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::map<std::string, std::string> values_;
  std::set<std::string> switches_;
  std::vector<std::string> positional_;
};

}  // namespace rendezvous::cli
