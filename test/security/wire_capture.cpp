// wire_capture: counts the UDP datagrams on the loopback interface (a raw AF_PACKET socket, as
// tcpdump reads them) and how often given byte patterns appear in their payloads, until
// SIGTERM; then writes a JSON report (run `wire_capture --help`). Needs CAP_NET_RAW (root in
// the test's private network namespace).
#include <arpa/inet.h>
#include <linux/if_ether.h>
#include <linux/if_packet.h>
#include <net/if.h>
#include <netinet/ip.h>
#include <netinet/udp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rendezvous/interfaces/command_line.h"

namespace {

std::atomic<bool> g_capture_stop{false};
void OnCaptureSignal(int) { g_capture_stop = true; }

const char* kCaptureAbout =
    R"(Reads every IPv4 UDP packet on --interface (default lo) with a raw packet socket until
SIGINT/SIGTERM, then writes --report: datagrams, udp_payload_bytes (UDP payloads, i.e. whole RTPS
messages), rtps_datagrams (payloads that start with "RTPS") and, per --marker TEXT and
--marker-double VALUE (its 8 little-endian bytes, as CDR writes a double on this host), the
number of datagrams that contain it, and under "domains" the datagrams and payload bytes per DDS
domain of the destination port (Fast DDS's default ports, 7400 + 250 * domain + offset). With
--domain D (repeatable) only datagrams to those domains' ports count, so other tests' traffic on
the same loopback is left out. Each datagram counts once (the copy the kernel loops back in, not
the outgoing one). Exit codes: 0 done, 1 socket error, 2 bad arguments.)";

struct Pattern {
  std::string name;
  std::string bytes;
  uint64_t datagrams = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("", "wire_capture");
  rendezvous::cli::Describe(&app, "wire_capture --report FILE [--marker TEXT...] [options]",
                            kCaptureAbout);
  std::string interface = "lo";
  std::string report;
  std::string ready_file;
  std::vector<std::string> markers;
  std::vector<double> doubles;
  std::vector<int> only_domains;
  app.add_option("--interface", interface, "network interface (default lo)");
  app.add_option("--report", report, "JSON report written at the end")->required();
  app.add_option("--ready", ready_file, "file created once the socket listens");
  app.add_option("--marker", markers, "a text to look for (repeatable)");
  app.add_option("--marker-double", doubles, "a double to look for (repeatable)");
  app.add_option("--domain", only_domains, "count only datagrams to this DDS domain (repeatable)");
  if (const auto code = rendezvous::cli::Parse(app, argc, argv)) return *code;

  std::vector<Pattern> patterns;
  for (const std::string& m : markers) {
    if (m.empty()) {
      std::cerr << "wire_capture: --marker is empty\n";
      return 2;
    }
    patterns.push_back({m, m});
  }
  for (double d : doubles) {
    std::string bytes(sizeof d, '\0');
    std::memcpy(bytes.data(), &d, sizeof d);  // host order: little endian on x86-64, as CDR
    char name[64];
    std::snprintf(name, sizeof name, "double:%.17g", d);
    patterns.push_back({name, bytes});
  }

  const int fd = ::socket(AF_PACKET, SOCK_RAW, htons(ETH_P_ALL));
  if (fd < 0) {
    std::cerr << "wire_capture: raw socket: " << std::strerror(errno)
              << " (needs CAP_NET_RAW: run as root in the test namespace)\n";
    return 1;
  }
  sockaddr_ll bind_to{};
  bind_to.sll_family = AF_PACKET;
  bind_to.sll_protocol = htons(ETH_P_ALL);
  bind_to.sll_ifindex = static_cast<int>(::if_nametoindex(interface.c_str()));
  if (bind_to.sll_ifindex == 0 ||
      ::bind(fd, reinterpret_cast<sockaddr*>(&bind_to), sizeof bind_to) != 0) {
    std::cerr << "wire_capture: cannot bind to interface " << interface << ": "
              << std::strerror(errno) << "\n";
    return 1;
  }
  std::signal(SIGINT, OnCaptureSignal);
  std::signal(SIGTERM, OnCaptureSignal);
  if (!ready_file.empty()) std::ofstream(ready_file) << "ready\n";

  uint64_t datagrams = 0, payload_bytes = 0, rtps = 0;
  std::map<int, std::pair<uint64_t, uint64_t>> per_domain;  // domain -> (datagrams, bytes)
  std::vector<char> buffer(1 << 17);
  while (!g_capture_stop) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) continue;
    sockaddr_ll from{};
    socklen_t from_len = sizeof from;
    const ssize_t n = ::recvfrom(fd, buffer.data(), buffer.size(), 0,
                                 reinterpret_cast<sockaddr*>(&from), &from_len);
    if (n <= 0) continue;
    if (from.sll_pkttype == PACKET_OUTGOING) continue;  // loopback: the incoming copy counts
    if (ntohs(from.sll_protocol) != ETH_P_IP) continue;
    // lo frames carry an (all-zero) Ethernet header.
    const size_t eth = from.sll_hatype == 772 /* ARPHRD_LOOPBACK */ ? sizeof(ethhdr) : 0;
    if (static_cast<size_t>(n) < eth + sizeof(iphdr)) continue;
    iphdr ip;
    std::memcpy(&ip, buffer.data() + eth, sizeof ip);
    if (ip.protocol != IPPROTO_UDP) continue;
    const size_t ip_len = static_cast<size_t>(ip.ihl) * 4;
    const size_t start = eth + ip_len + sizeof(udphdr);
    if (static_cast<size_t>(n) < start) continue;
    const std::string payload(buffer.data() + start, static_cast<size_t>(n) - start);
    udphdr udp;
    std::memcpy(&udp, buffer.data() + eth + ip_len, sizeof udp);
    const int port = ntohs(udp.dest);
    const int domain = port >= 7400 ? (port - 7400) / 250 : -1;
    if (!only_domains.empty() &&
        std::find(only_domains.begin(), only_domains.end(), domain) == only_domains.end())
      continue;
    if (domain >= 0) {
      auto& d = per_domain[domain];
      ++d.first;
      d.second += payload.size();
    }
    ++datagrams;
    payload_bytes += payload.size();
    rtps += payload.rfind("RTPS", 0) == 0;
    for (Pattern& pat : patterns) pat.datagrams += payload.find(pat.bytes) != std::string::npos;
  }
  ::close(fd);
  nlohmann::json r;
  r["interface"] = interface;
  r["datagrams"] = datagrams;
  r["udp_payload_bytes"] = payload_bytes;
  r["rtps_datagrams"] = rtps;
  nlohmann::json m = nlohmann::json::object();
  for (const Pattern& pat : patterns) m[pat.name] = pat.datagrams;
  r["markers"] = m;
  nlohmann::json domains = nlohmann::json::object();
  for (const auto& [domain, d] : per_domain) {
    domains[std::to_string(domain)] = {{"datagrams", d.first}, {"bytes", d.second}};
  }
  r["domains"] = domains;
  std::ofstream out(report);
  out << r.dump(2) << "\n";
  if (!out) {
    std::cerr << "wire_capture: cannot write " << report << "\n";
    return 1;
  }
  return 0;
}
