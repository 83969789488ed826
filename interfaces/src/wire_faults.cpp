#include "rendezvous/interfaces/wire_faults.h"

#include <nlohmann/json.hpp>
#include <sstream>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/params.h"

namespace rendezvous {

bool WireFaults::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why != nullptr) *why = m;
    return false;
  };
  // Above 90 % loss a reliable protocol spends its time on resends; nothing real is tested.
  if (!(loss >= 0 && loss <= 0.9)) return fail("loss must be in [0, 0.9]");
  if (!(duplicate >= 0 && duplicate <= 1)) return fail("duplicate must be in [0, 1]");
  if (!(reorder >= 0 && reorder <= 1)) return fail("reorder must be in [0, 1]");
  if (delay_ms > 1000) return fail("delay_ms must be in [0, 1000]");
  return true;
}

WireFaults WireFaults::FromParams(const ParamNode& n) {
  n.RequireOnlyKeys({"loss", "duplicate", "reorder", "delay_ms", "seed"});
  WireFaults f;
  f.loss = n.GetDouble("loss", f.loss);
  f.duplicate = n.GetDouble("duplicate", f.duplicate);
  f.reorder = n.GetDouble("reorder", f.reorder);
  const long delay = n.GetInt("delay_ms", 0);
  if (delay < 0 || delay > 1000) throw ConfigError(n.Where("delay_ms"), "must be in [0, 1000]");
  f.delay_ms = static_cast<uint32_t>(delay);
  const long seed = n.GetInt("seed", 1);
  if (seed < 0) throw ConfigError(n.Where("seed"), "must be >= 0");
  f.seed = static_cast<uint64_t>(seed);
  std::string why;
  if (!f.IsValid(&why)) {
    const std::string field = why.substr(0, why.find(' '));
    throw ConfigError(n.Where(field), why.substr(why.find(' ') + 1));
  }
  return f;
}

std::string WireFaults::ToYaml() const {
  std::ostringstream out;
  out.precision(17);
  out << "{loss: " << loss << ", duplicate: " << duplicate << ", reorder: " << reorder
      << ", delay_ms: " << delay_ms << ", seed: " << seed << "}";
  return out.str();
}

Json WireFaultsJson(const WireFaults& f, const WireFaultCounts& c) {
  Json j;
  j["loss"] = f.loss;
  j["duplicate"] = f.duplicate;
  j["reorder"] = f.reorder;
  j["delay_ms"] = f.delay_ms;
  j["seed"] = f.seed;
  j["datagrams"] = c.datagrams;
  j["dropped"] = c.dropped;
  j["duplicated"] = c.duplicated;
  j["reordered"] = c.reordered;
  j["delayed"] = c.delayed;
  return j;
}

}  // namespace rendezvous
