#include "netns_hosts.h"

#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::cli {
namespace {

// The experiment's own link: inside namespaces nobody else can reach.
constexpr char kHostsSubnet[] = "10.231.0.";

std::string Quoted(const std::vector<std::string>& argv) {
  std::string s;
  for (const auto& a : argv) s += (s.empty() ? "" : " ") + a;
  return s;
}

// Runs `argv` (no shell), returns its stdout; throws Error with its output on failure.
std::string RunCommand(const std::vector<std::string>& argv, bool check = true) {
  std::string cmd;
  for (const auto& a : argv) cmd += (cmd.empty() ? "" : " ") + std::string("'") + a + "'";
  cmd += " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) throw Error("cannot run " + Quoted(argv));
  std::string out;
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
  const int status = ::pclose(pipe);
  if (check && !(WIFEXITED(status) && WEXITSTATUS(status) == 0)) {
    throw Error("hosts.mode netns: `" + Quoted(argv) + "` failed: " + out +
                " (needs root and iproute2)");
  }
  return out;
}

std::string Number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

HostsParams HostsParams::FromParams(const ParamNode& n) {
  n.RequireOnlyKeys({"mode", "rate_kbit", "delay_ms", "loss"});
  HostsParams p;
  p.mode = n.GetString("mode", p.mode);
  if (p.mode != "localhost" && p.mode != "netns")
    throw ConfigError(n.Where("mode"), "must be localhost or netns (got '" + p.mode + "')");
  p.rate_kbit = n.GetDouble("rate_kbit", p.rate_kbit);
  p.delay_ms = n.GetDouble("delay_ms", p.delay_ms);
  p.loss = n.GetDouble("loss", p.loss);
  if (!(p.rate_kbit >= 0)) throw ConfigError(n.Where("rate_kbit"), "must be >= 0");
  if (!(p.delay_ms >= 0 && p.delay_ms <= 10000))
    throw ConfigError(n.Where("delay_ms"), "must be in [0, 10000]");
  if (!(p.loss >= 0 && p.loss <= 0.5)) throw ConfigError(n.Where("loss"), "must be in [0, 0.5]");
  return p;
}

NetnsHosts::NetnsHosts(const std::string& tag, size_t robots, const HostsParams& params)
    : hub_("rdv" + tag + "hub"), params_(params) {
  if (robots > 250) throw ConfigError("hosts.mode", "netns takes at most 250 robots");
  try {
    RunCommand({"ip", "netns", "add", hub_});
    RunCommand({"ip", "-n", hub_, "link", "add", "br0", "type", "bridge"});
    RunCommand({"ip", "-n", hub_, "link", "set", "br0", "up"});
    for (size_t k = 0; k < robots; ++k) {
      const std::string ns = "rdv" + tag + "r" + std::to_string(k);
      RunCommand({"ip", "netns", "add", ns});
      names_.push_back(ns);
      const std::string hub_end = "h" + std::to_string(k);
      RunCommand({"ip", "-n", ns, "link", "add", "v0", "type", "veth", "peer", "name", hub_end,
                  "netns", hub_});
      RunCommand({"ip", "-n", ns, "addr", "add", Address(k) + "/24", "dev", "v0"});
      RunCommand({"ip", "-n", ns, "link", "set", "lo", "up"});
      RunCommand({"ip", "-n", ns, "link", "set", "v0", "up"});
      RunCommand({"ip", "-n", hub_, "link", "set", hub_end, "master", "br0"});
      RunCommand({"ip", "-n", hub_, "link", "set", hub_end, "up"});
      if (params.rate_kbit > 0 || params.delay_ms > 0 || params.loss > 0) Shape(ns);
    }
  } catch (...) {
    for (const auto& ns : names_) RunCommand({"ip", "netns", "del", ns}, false);
    RunCommand({"ip", "netns", "del", hub_}, false);
    throw;
  }
}

void NetnsHosts::Shape(const std::string& ns) {
  const std::vector<std::string> in_ns = {"ip", "netns", "exec", ns};
  auto cmd = [&](std::vector<std::string> tail) {
    std::vector<std::string> c = in_ns;
    c.insert(c.end(), tail.begin(), tail.end());
    return c;
  };
  std::vector<std::string> netem = cmd({"tc", "qdisc", "add", "dev", "v0", "root", "netem"});
  if (params_.delay_ms > 0) netem.insert(netem.end(), {"delay", Number(params_.delay_ms) + "ms"});
  if (params_.loss > 0) netem.insert(netem.end(), {"loss", Number(100.0 * params_.loss) + "%"});
  if (params_.rate_kbit > 0)
    netem.insert(netem.end(), {"rate", Number(params_.rate_kbit) + "kbit"});
  netem.insert(netem.end(), {"limit", "10000"});  // a discovery burst at a low rate
  const std::string out = RunCommand(netem, false);
  if (out.empty()) {
    shaper_ = "netem";
    return;
  }
  // Kernels built without netem (CONFIG_NET_SCH_NETEM): the rate by a token bucket, the loss
  // by an nftables rule that drops each packet leaving v0 with probability `loss`; no delay.
  if (out.find("unknown") == std::string::npos) {
    throw Error("hosts.mode netns: `" + Quoted(netem) + "` failed: " + out);
  }
  if (params_.delay_ms > 0) {
    throw ConfigError("hosts.delay_ms",
                      "this kernel has no netem qdisc (CONFIG_NET_SCH_NETEM), which delays "
                      "packets; delay the radios' datagrams with radio.wire_faults.delay_ms");
  }
  shaper_ = "tbf+nftables";
  if (params_.rate_kbit > 0) {
    RunCommand(cmd({"tc", "qdisc", "add", "dev", "v0", "root", "tbf", "rate",
                    Number(params_.rate_kbit) + "kbit", "burst", "32kbit", "latency", "400ms"}));
  }
  if (params_.loss > 0) {
    const long per_million = std::lround(params_.loss * 1e6);
    RunCommand(cmd({"nft", "add", "table", "inet", "rdv"}));
    RunCommand(cmd(
        {"nft", "add", "chain", "inet", "rdv", "out", "{ type filter hook output priority 0; }"}));
    RunCommand(cmd({"nft", "add", "rule", "inet", "rdv", "out", "oifname", "v0", "numgen", "random",
                    "mod", "1000000", "<", std::to_string(per_million), "counter", "drop"}));
  }
}

NetnsHosts::~NetnsHosts() {
  for (const auto& ns : names_) RunCommand({"ip", "netns", "del", ns}, false);
  RunCommand({"ip", "netns", "del", hub_}, false);
}

std::string NetnsHosts::Address(size_t k) const { return kHostsSubnet + std::to_string(k + 1); }

std::vector<std::string> NetnsHosts::Peers(size_t k) const {
  std::vector<std::string> out;
  for (size_t j = 0; j < names_.size(); ++j)
    if (j != k) out.push_back(Address(j));
  return out;
}

std::vector<std::string> NetnsHosts::Prefix(size_t k) const {
  return {"/usr/bin/nsenter", "--net=/run/netns/" + names_[k], "--"};
}

Json NetnsHosts::Report(const std::vector<uint32_t>& robot_ids) const {
  Json r;
  r["mode"] = params_.mode;
  r["rate_kbit"] = params_.rate_kbit;
  r["delay_ms"] = params_.delay_ms;
  r["loss"] = params_.loss;
  r["shaper"] = shaper_;
  Json hosts = Json::array();
  for (size_t k = 0; k < names_.size(); ++k) {
    Json h;
    h["robot"] = k < robot_ids.size() ? robot_ids[k] : k;
    h["namespace"] = names_[k];
    h["address"] = Address(k);
    try {
      const Json links = ParseJson(RunCommand({"ip", "-n", names_[k], "-s", "-j", "link", "show"}),
                                   "ip -s -j link show");
      Json names = Json::array();
      for (const Json& l : links) {
        const std::string name = l.value("ifname", "");
        names.push_back(name);
        if (name != "v0") continue;
        const Json& stats = l.at("stats64");
        h["tx_bytes"] = stats.at("tx").value("bytes", uint64_t{0});
        h["tx_packets"] = stats.at("tx").value("packets", uint64_t{0});
        h["rx_bytes"] = stats.at("rx").value("bytes", uint64_t{0});
        h["rx_packets"] = stats.at("rx").value("packets", uint64_t{0});
      }
      h["interfaces"] = std::move(names);
      const Json qdiscs = ParseJson(RunCommand({"ip", "netns", "exec", names_[k], "tc", "-s", "-j",
                                                "qdisc", "show", "dev", "v0"}),
                                    "tc -s -j qdisc show");
      uint64_t dropped = 0;
      for (const Json& q : qdiscs) dropped += q.value("drops", uint64_t{0});
      if (shaper_ == "tbf+nftables" && params_.loss > 0) {
        const Json rules = ParseJson(RunCommand({"ip", "netns", "exec", names_[k], "nft", "-j",
                                                 "list", "table", "inet", "rdv"}),
                                     "nft -j list table");
        for (const Json& item : rules.at("nftables")) {
          if (!item.contains("rule")) continue;
          for (const Json& e : item["rule"].value("expr", Json::array())) {
            if (e.contains("counter")) dropped += e["counter"].value("packets", uint64_t{0});
          }
        }
      }
      h["dropped_packets"] = dropped;
    } catch (const std::exception& e) {
      h["error"] = e.what();
    }
    hosts.push_back(std::move(h));
  }
  r["hosts"] = std::move(hosts);
  return r;
}

}  // namespace rendezvous::cli
