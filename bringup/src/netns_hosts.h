// Several hosts for real on one machine (experiment section `hosts`, mode: netns): one network
// namespace per robot, each with loopback and one veth link to a bridge in a hub namespace,
// shaped with tc netem (rate, delay, loss; on kernels without netem, tbf and nftables). Made when
// the run starts, removed when it ends (also on failure). None of these namespaces is linked to the
// host's own network, so nothing can leave the machine; the robots' processes run inside their
// namespace (nsenter).
#pragma once

#include <string>
#include <vector>

#include "rendezvous/interfaces/json.h"
#include "rendezvous/interfaces/params.h"

namespace rendezvous::cli {

struct HostsParams {
  std::string mode = "localhost";  ///< localhost (every robot on 127.0.0.1) or netns
  double rate_kbit = 0.0;          ///< netem rate of each robot's link, kbit/s (0: unlimited)
  double delay_ms = 0.0;           ///< netem delay of each robot's outgoing packets
  double loss = 0.0;               ///< netem loss probability of each packet, [0, 0.5]

  bool netns() const { return mode == "netns"; }
  /// Reads the `hosts` section; throws ConfigError naming the field.
  static HostsParams FromParams(const ParamNode& node);
};

class NetnsHosts {
 public:
  /// Creates the namespaces and links for `robots` robots; `tag` makes the names unique (the
  /// runner's pid). Needs root; throws Error with the failing command and its message.
  NetnsHosts(const std::string& tag, size_t robots, const HostsParams& params);
  ~NetnsHosts();  ///< removes every namespace it made
  NetnsHosts(const NetnsHosts&) = delete;
  NetnsHosts& operator=(const NetnsHosts&) = delete;

  /// Robot k's (0-based position) namespace name, address and the others' addresses.
  const std::string& Namespace(size_t k) const { return names_[k]; }
  std::string Address(size_t k) const;
  std::vector<std::string> Peers(size_t k) const;
  /// The argv prefix that runs a command in robot k's namespace.
  std::vector<std::string> Prefix(size_t k) const;
  /// {mode, rate_kbit, delay_ms, loss, shaper, hosts: [{robot, namespace, address, interfaces,
  /// tx_bytes, tx_packets, rx_bytes, rx_packets, dropped_packets}]}: read from the kernel's
  /// counters of each robot's link (qdisc drops, and the nftables loss rule's), before the
  /// namespaces go.
  Json Report(const std::vector<uint32_t>& robot_ids) const;

 private:
  void Shape(const std::string& ns);
  std::vector<std::string> names_;
  std::string shaper_ = "none";  // netem, or tbf+nftables on kernels without netem
  std::string hub_;
  HostsParams params_;
};

}  // namespace rendezvous::cli
