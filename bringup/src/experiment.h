// Experiment files for `rendezvous run`: what to run (dataset or built-in world), how many
// robots, DDS domains, the radio between robots, and the optimizer's settings.
#pragma once

#include <string>
#include <vector>

#include "netns_hosts.h"
#include "rendezvous/interfaces/params.h"
#include "rendezvous/interfaces/wire_faults.h"
#include "rendezvous/optimizer/dgs.h"

namespace rendezvous::cli {

struct RendezvousWindow {
  double start_s = 0.0;  ///< seconds after the start of the experiment
  double end_s = 1e9;
};

struct ExperimentConfig {
  std::string name = "experiment";
  std::string dataset =
      "grid";  ///< "grid" (built-in pose-graph world), "objects" (built-in object
               ///< world, see the simulator section) or a path (relative: under RENDEZVOUS_DATA)
  int robots = 0;       ///< split a single g2o file into N robots; grid: robot count
  int grid_side = 4;    ///< grid world: poses per robot = side^3
  long seed = 1;        ///< grid world seed
  int domain_base = 0;  ///< the k-th robot uses domain domain_base + k, the team domain_base + 100
  double timeout_s = 600.0;  ///< stop everything after this long
  /// Graph teams: a robot's optimizer process killed by a signal is started again, at most this
  /// many times, and resumes from its journal (DgsJournal); 0: a crash fails the run.
  int restarts = 0;
  /// Graph teams (dgs, dgs-refine): a robot whose optimizer died (killed, no restart left) and
  /// sent nothing for this long is lost; the others finish without it (DgsComponentParams::
  /// lost_after_s) and report.json says which parts of the map are missing (`lost_robots`,
  /// `missing`). Wall-clock seconds; 0 (default): a robot that dies fails the run.
  double lost_after_s = 0.0;
  /// experiment.security: DDS Security on every participant (Fast DDS's builtin.PKI-DH,
  /// builtin.Access-Permissions, builtin.AES-GCM-GMAC), certificates made in OUT/security by
  /// bringup/scripts/make_certificates.sh. Default false.
  bool security = false;
  /// experiment.security_rtps_protection: the governance's rtps_protection_kind, ENCRYPT
  /// (default), SIGN or NONE (data, metadata, discovery and liveliness stay ENCRYPT). Fast DDS
  /// 2.9.1 (Debian 12) aborts on full-size RTPS messages under ENCRYPT or SIGN, so the
  /// condensed method (1400-byte samples) needs NONE.
  std::string security_rtps_protection = "ENCRYPT";
  // Radio (between robots only).
  double bytes_per_second = 0.0;  ///< per robot's outgoing link, 0 = unlimited
  int period_ms = 100;            ///< flow-controller period
  double loss = 0.0;              ///< probability that the radio drops a sample
  double range_m = 0.0;           ///< object experiments: radio range on the true positions;
                                  ///< 0: the simulator's comm_range_m
  std::vector<RendezvousWindow> windows;  ///< when links are up (default: always)
  /// radio.wire_faults: loss, duplication, reordering and delay of the radios' datagrams, which
  /// Fast DDS's reliable protocol repairs (unlike `loss`, which drops samples). Off by default.
  WireFaults wire_faults;
  /// hosts: every robot on localhost (default), or each in its own network namespace on shaped
  /// veth links (mode: netns, rate_kbit, delay_ms, loss; graph teams, needs root).
  HostsParams hosts;
  // Optimizer.
  std::string method = "dgs";  ///< dgs (two stages), dgs-refine or condensed (Lazaro et al.)
  optimizer::DgsParams dgs;    ///< jacobi, sor_gamma, flagged_init, tolerances, max_iterations
  /// Outlier loop closures (optimizer.robust): none, pcm, gnc or pcm+gnc. Pose-graph
  /// experiments only (dgs, dgs-refine): rejection runs in process before the DDS team solve.
  /// Default pcm+gnc where rejection is wired (dgs and dgs-refine graph teams); condensed and
  /// the object, MR.CLAM and RGB-D missions run without it unless asked (then an error).
  std::string robust = "pcm+gnc";
  bool robust_explicit = false;  ///< optimizer.robust given in the file
  /// optimizer.robust_edges: which loop closures GNC judges, all (default, intra-robot ones
  /// too) or inter (inter-robot only).
  std::string robust_edges = "all";
  std::string robust_where = "optimizer.robust";  ///< file:line of the key, for errors

  /// Reads and validates; every error names the file, line and field.
  static ExperimentConfig Load(const std::string& path);
  static ExperimentConfig FromParams(const ParamNode& root);

  /// "  wire_faults: {...}\n" for robot `robot`'s radio params (its own seed), or "" without
  /// faults.
  std::string WireFaultsYaml(uint32_t robot) const;
};

}  // namespace rendezvous::cli
