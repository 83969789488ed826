#include "link_setup.h"

#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <set>

namespace rendezvous::cli {
namespace {

// The number at `path` below `j`, or `fallback` when it is missing (files of older runs).
double NumberAt(const Json* j, std::initializer_list<const char*> path, double fallback = 0.0) {
  for (const char* k : path) {
    if (!j) return fallback;
    j = JsonFind(*j, k);
  }
  return j && j->is_number() ? j->get<double>() : fallback;
}

// A byte or item count at `path` below `j`, or 0.
uint64_t CountAt(const Json* j, std::initializer_list<const char*> path) {
  const double n = NumberAt(j, path);
  return n > 0 ? static_cast<uint64_t>(std::llround(n)) : 0;
}

// r's radio link entry to `peer`, or null.
const Json* LinkTo(const ObjectRunData& d, uint32_t r, uint32_t peer) {
  auto it = d.radio_links.find(r);
  if (it == d.radio_links.end()) return nullptr;
  if (!it->second.is_array()) return nullptr;
  for (const Json& l : it->second) {
    const Json* to = JsonFind(l, "to");
    if (to && to->is_number() && static_cast<uint32_t>(to->get<double>()) == peer) return &l;
  }
  return nullptr;
}

// What `to`'s cloud_exchange received from `from`, or null.
const Json* CloudFrom(const ObjectRunData& d, uint32_t to, uint32_t from) {
  auto it = d.cloud_exchanges.find(to);
  if (it == d.cloud_exchanges.end()) return nullptr;
  const Json* received = JsonFind(it->second, "received");
  if (!received || !received->is_array()) return nullptr;
  for (const Json& e : *received) {
    if (static_cast<uint32_t>(NumberAt(&e, {"from"}, -1)) == from) return &e;
  }
  return nullptr;
}

}  // namespace

void WriteLinkSetup(const ObjectRunData& d, Json* report) {
  const bool clouds = d.exchange == "point_clouds";
  const uint32_t n = static_cast<uint32_t>(d.missions.size());
  Json setup, wire, wire_mission, seconds;
  Json pairs = Json::array();
  uint64_t total_obj = 0, total_estimate = 0;
  for (uint32_t r = 0; r < n; ++r) {
    const std::string k = "robot" + std::to_string(r);
    uint64_t obj = 0, pc = 0, w = 0, wm = 0;
    std::set<uint32_t> met;
    for (uint32_t q = 0; q < n; ++q) {
      const Json* l = q == r ? nullptr : LinkTo(d, r, q);
      if (!l) continue;
      // Object-level link set-up: object lists or local maps, and the loop closures.
      const uint64_t o = CountAt(l, {"payload_sent", "object_map", "bytes"}) +
                         CountAt(l, {"payload_sent", "local_map", "bytes"}) +
                         CountAt(l, {"payload_sent", "loop_closures", "bytes"});
      const uint64_t c = CountAt(l, {"payload_sent", "cloud_chunk", "bytes"});
      obj += o;
      pc += c;
      w += CountAt(l, {"wire_bytes_while_up"});
      wm += CountAt(l, {"wire_bytes"});
      const double up_s = NumberAt(l, {"first_up_s"}, -1);
      if (up_s < 0) continue;  // never met
      met.insert(q);
      Json p;
      p["from"] = r;
      p["to"] = q;
      p["payload_bytes"] = clouds ? c : o;
      p["wire_bytes"] = CountAt(l, {"wire_bytes_while_up"});
      p["wire_bytes_mission"] = CountAt(l, {"wire_bytes"});
      p["first_up_s"] = up_s;
      const std::string name = std::to_string(r) + "->" + std::to_string(q);
      Json s;
      if (clouds) {
        const Json* in = CloudFrom(d, q, r);
        const double t = in ? NumberAt(in, {"link_setup_s"}, -1) : -1;
        s = t >= 0 ? Json(t) : Json("incomplete");
        p["cloud_points"] = CountAt(in, {"points"});
        p["chunks_received"] = CountAt(in, {"chunks_received"});
        p["chunks_total"] = CountAt(in, {"chunks_total"});
      } else {
        // Until q's radio handed q the first object list (or local map) of r.
        const Json* back = LinkTo(d, q, r);
        const char* what = d.exchange == "local_maps" ? "local_map" : "object_map";
        const double first = back ? NumberAt(back, {"payload_received", what, "first_s"}, -1) : -1;
        const double q_up = back ? NumberAt(back, {"first_up_s"}, -1) : -1;
        s = first >= 0 && q_up >= 0 ? Json(first - q_up) : Json("never");
      }
      p["seconds"] = s;
      seconds[name] = std::move(s);
      pairs.push_back(std::move(p));
    }
    setup["objects"][k] = obj;
    if (clouds) {
      setup["point_clouds"][k] = pc;
    } else {
      const uint64_t estimate =
          CountAt(&d.missions.at(r), {"memory_bytes", "point_cloud_map"}) * met.size();
      setup["point_clouds_estimate"][k] = estimate;
      total_estimate += estimate;
    }
    total_obj += obj;
    wire[k] = w;
    wire_mission[k] = wm;
  }
  (*report)["exchange"] = d.exchange;
  (*report)["link_setup_bytes"] = std::move(setup);
  (*report)["link_setup_wire_bytes"] = std::move(wire);
  (*report)["link_setup_wire_bytes_mission"] = std::move(wire_mission);
  (*report)["link_setup_pairs"] = std::move(pairs);
  (*report)["link_setup_seconds"] = seconds.is_null() ? Json::object() : std::move(seconds);
  if (!clouds) {
    (*report)["link_setup_ratio_point_clouds_estimate_over_objects"] =
        total_obj > 0 ? static_cast<double>(total_estimate) / static_cast<double>(total_obj) : 0.0;
  }
}

}  // namespace rendezvous::cli
