#include "experiment.h"

#include <cmath>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/optimizer/robust.h"

namespace rendezvous::cli {

ExperimentConfig ExperimentConfig::Load(const std::string& path) {
  return FromParams(ParamNode::LoadFile(path));
}

ExperimentConfig ExperimentConfig::FromParams(const ParamNode& root) {
  // simulator, mapper, alignment, local_maps and objects are read by the object experiment
  // (dataset: objects).
  // player and pyfg are read by the PyFG experiment (a .pyfg dataset); its mapper section holds
  // the point-landmark mapper's keys. rgbd, player, discovery and matcher are read by the RGB-D
  // experiment (an rgbd section; player then holds rgbd_player's keys).
  root.RequireOnlyKeys({"experiment", "radio", "optimizer", "simulator", "mapper", "alignment",
                        "objects", "team_optimizer", "player", "pyfg", "rgbd", "discovery",
                        "matcher", "local_maps", "hosts"});
  ExperimentConfig c;
  const ParamNode e = root.Section("experiment");
  e.RequireOnlyKeys({"name", "dataset", "robots", "grid_side", "seed", "domain_base", "timeout_s",
                     "restarts", "lost_after_s", "security", "security_rtps_protection"});
  c.name = e.GetString("name", c.name);
  c.dataset = e.GetString("dataset", c.dataset);
  c.robots = static_cast<int>(e.GetInt("robots", c.robots));
  c.grid_side = static_cast<int>(e.GetInt("grid_side", c.grid_side));
  c.seed = e.GetInt("seed", c.seed);
  c.domain_base = static_cast<int>(e.GetInt("domain_base", c.domain_base));
  c.timeout_s = e.GetDouble("timeout_s", c.timeout_s);
  c.restarts = static_cast<int>(e.GetInt("restarts", c.restarts));
  if (c.restarts < 0 || c.restarts > 100)
    throw ConfigError(e.Where("restarts"), "must be in [0, 100]");
  c.lost_after_s = e.GetDouble("lost_after_s", c.lost_after_s);
  if (!(c.lost_after_s >= 0) || !std::isfinite(c.lost_after_s))
    throw ConfigError(e.Where("lost_after_s"), "must be >= 0 seconds (0: never)");
  c.security = e.GetBool("security", c.security);
  c.security_rtps_protection = e.GetString("security_rtps_protection", c.security_rtps_protection);
  if (c.security_rtps_protection != "ENCRYPT" && c.security_rtps_protection != "SIGN" &&
      c.security_rtps_protection != "NONE") {
    throw ConfigError(e.Where("security_rtps_protection"),
                      "must be ENCRYPT, SIGN or NONE (got '" + c.security_rtps_protection + "')");
  }
  if (c.robots < 0 || c.robots > 52) throw ConfigError(e.Where("robots"), "must be in [0, 52]");
  if (c.grid_side < 2) throw ConfigError(e.Where("grid_side"), "must be >= 2");
  // Robot k uses domain_base + k, the team domain_base + 100; DDS domain ids end at 232.
  if (c.domain_base < 0 || c.domain_base > 130)
    throw ConfigError(e.Where("domain_base"), "must be in [0, 130]");
  if (!(c.timeout_s > 0)) throw ConfigError(e.Where("timeout_s"), "must be > 0");

  const ParamNode r = root.Section("radio");
  // links and measured_hold_s: the PyFG experiment's (range model or measured ranges).
  r.RequireOnlyKeys({"bytes_per_second", "period_ms", "loss", "rendezvous", "range_m", "links",
                     "measured_hold_s", "wire_faults"});
  c.range_m = r.GetDouble("range_m", c.range_m);
  if (!(c.range_m >= 0)) throw ConfigError(r.Where("range_m"), "must be >= 0");
  c.bytes_per_second = r.GetDouble("bytes_per_second", c.bytes_per_second);
  c.period_ms = static_cast<int>(r.GetInt("period_ms", c.period_ms));
  c.loss = r.GetDouble("loss", c.loss);
  if (c.bytes_per_second < 0) throw ConfigError(r.Where("bytes_per_second"), "must be >= 0");
  if (c.period_ms < 1) throw ConfigError(r.Where("period_ms"), "must be >= 1");
  if (!(c.loss >= 0 && c.loss < 1)) throw ConfigError(r.Where("loss"), "must be in [0, 1)");
  c.wire_faults = WireFaults::FromParams(r.Section("wire_faults"));
  c.hosts = HostsParams::FromParams(root.Section("hosts"));
  for (const ParamNode& w : r.Items("rendezvous")) {
    w.RequireOnlyKeys({"start_s", "end_s"});
    RendezvousWindow win;
    win.start_s = w.RequireDouble("start_s");
    win.end_s = w.RequireDouble("end_s");
    if (!(win.end_s > win.start_s)) throw ConfigError(w.Where("end_s"), "must be after start_s");
    c.windows.push_back(win);
  }

  const ParamNode o = root.Section("optimizer");
  std::set<std::string> keys = optimizer::DgsParamKeys();
  keys.insert("method");
  keys.insert({"robust", "robust_edges"});
  o.RequireOnlyKeys(keys);
  c.method = o.GetString("method", c.method);
  if (c.method != "dgs" && c.method != "dgs-refine" && c.method != "condensed") {
    throw ConfigError(o.Where("method"),
                      "must be dgs, dgs-refine or condensed (got '" + c.method + "')");
  }
  c.dgs = optimizer::ReadDgsParams(o);
  c.robust_where = o.Where("robust");
  c.robust_explicit = o.Has("robust");
  c.robust = optimizer::ToString(
      optimizer::RobustModeFromString(o.GetString("robust", c.robust), c.robust_where));
  if (c.robust != "none" && c.method == "condensed") {
    if (c.robust_explicit) {
      throw ConfigError(c.robust_where,
                        "condensed does not reject outliers (use dgs or dgs-refine)");
    }
    c.robust = "none";  // the default applies where rejection is wired
  }
  c.robust_edges = o.GetString("robust_edges", c.robust_edges);
  if (c.robust_edges != "inter" && c.robust_edges != "all") {
    throw ConfigError(o.Where("robust_edges"),
                      "must be inter or all (got '" + c.robust_edges + "')");
  }
  // Fast DDS 2.9.1 aborts (an assertion in RTPSStatisticsMessages.hpp) when RTPS-level
  // protection meets the condensed graphs' full 1400-byte messages on the radio.
  if (c.security && c.method == "condensed" && c.security_rtps_protection != "NONE") {
    throw ConfigError(e.Where("security_rtps_protection"),
                      "optimizer.method condensed with experiment.security needs "
                      "security_rtps_protection: NONE (Fast DDS 2.9.1 aborts on full-size "
                      "messages under RTPS protection; data, metadata and discovery stay "
                      "encrypted)");
  }
  // dgs-refine: the two stages, then refinement to the optimum, over DDS like the stages.
  if (c.method == "dgs-refine") c.dgs.refine = true;
  return c;
}

std::string ExperimentConfig::WireFaultsYaml(uint32_t robot) const {
  if (!wire_faults.Any()) return "";
  WireFaults f = wire_faults;
  f.seed = wire_faults.seed * 1000 + robot;  // each radio its own stream
  return "  wire_faults: " + f.ToYaml() + "\n";
}

}  // namespace rendezvous::cli
