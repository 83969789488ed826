// The local-map message (idl/local_map.idl) as a plain struct, its encoded size (the CDR bytes
// Fast DDS serialises, encapsulation included) and its split into samples of at most one
// Ethernet frame (Lazaro et al., IROS 2013, Sec. IV: messages that fit in 1400 bytes).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "rendezvous/object_slam/local_maps.h"
#include "rendezvous/optimizer/condensed_messages.h"

namespace rendezvous::object_slam {

/// One sample of LocalMap_: some of the map's nodes and measurements.
struct LocalMapPart {
  uint32_t from_robot = 0;
  uint32_t version = 0;
  uint16_t part = 0;
  uint16_t parts = 1;
  uint64_t stamp_ns = 0;
  std::vector<optimizer::LocalMapNode> nodes;
  std::vector<SensedObject> objects;
};

/// CDR size of the sample (4-byte encapsulation header plus the aligned fields).
size_t EncodedSize(const LocalMapPart& part);

/// Splits a local map into parts of at most max_bytes each (EncodedSize): its nodes in order,
/// then its measurements in order; an empty map is one part. The joint covariance is not
/// sent (the nodes' own marginals are). Throws ValueError when max_bytes cannot hold one item.
std::vector<LocalMapPart> SplitLocalMap(const SensedLocalMap& map, uint32_t version,
                                        uint64_t stamp_ns,
                                        size_t max_bytes = optimizer::kEthernetPayloadBytes);

/// Collects one sender's parts into its newest complete local map; an older version than the
/// newest complete one is dropped.
class LocalMapAssembler {
 public:
  /// Adds one part; the whole map when it completed a version newer than the last complete
  /// one. Throws ValueError for an inconsistent part (part >= parts, parts changed within a
  /// version, more than optimizer::kMaxParts) or a completed map with a node twice or a
  /// measurement at a node the map does not have.
  std::optional<SensedLocalMap> Add(const LocalMapPart& part);
  uint32_t latest_version() const { return latest_version_; }

 private:
  optimizer::PartCollector<LocalMapPart> collector_;
  uint32_t latest_version_ = 0;
  bool has_latest_ = false;
};

}  // namespace rendezvous::object_slam
