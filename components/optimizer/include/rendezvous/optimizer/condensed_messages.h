// The two messages of the condensed-measurement protocol (Lazaro et al., IROS 2013, Sec. IV-A)
// as plain structs, their encoded size (the CDR bytes Fast DDS serialises for
// idl/condensed.idl, encapsulation included) and their split into samples of at most one
// Ethernet frame.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/pose_graph.h"
#include "rendezvous/optimizer/condensed.h"

namespace rendezvous::optimizer {

/// The paper's message bound: "possibly fitting within an Ethernet frame (1400 bytes)".
inline constexpr size_t kEthernetPayloadBytes = 1400;

/// One sample of CondensedGraph_.
struct CondensedPart {
  uint32_t from_robot = 0;
  uint32_t to_robot = 0;
  uint32_t version = 0;
  uint16_t part = 0;
  uint16_t parts = 1;
  Key gauge;
  std::vector<RelativePoseFactor> factors;
};

/// One sample of MatchedNodes_: variables of to_robot's graph (poses or object landmarks) that
/// from_robot matched.
struct MatchedNodesPart {
  uint32_t from_robot = 0;
  uint32_t to_robot = 0;
  uint32_t version = 0;
  uint16_t part = 0;
  uint16_t parts = 1;
  std::vector<Key> nodes;
};

/// CDR size of the sample (4-byte encapsulation header plus the aligned fields).
size_t EncodedSize(const CondensedPart& part);
size_t EncodedSize(const MatchedNodesPart& part);

/// Splits a condensed graph into parts of at most max_bytes each (EncodedSize), in factor
/// order; an empty graph is one part. Throws ValueError when max_bytes cannot hold one factor.
std::vector<CondensedPart> SplitCondensed(const CondensedGraph& graph, uint32_t to_robot,
                                          uint32_t version,
                                          size_t max_bytes = kEthernetPayloadBytes);
/// The same for a list of matched nodes.
std::vector<MatchedNodesPart> SplitMatchedNodes(uint32_t from_robot, uint32_t to_robot,
                                                uint32_t version, const std::vector<Key>& nodes,
                                                size_t max_bytes = kEthernetPayloadBytes);

/// Most parts one message may have (a condensed graph of 5 * 1024 factors), and most
/// incomplete versions kept per sender: a hostile sender cannot make a robot hold more.
inline constexpr uint16_t kMaxParts = 1024;
inline constexpr size_t kMaxPendingVersions = 4;

/// Collects the parts of one sender's messages by version: Add returns every part of a
/// version once all of them arrived (in any order, duplicates ignored) and then forgets that
/// version, so a complete resend completes it again. Of the incomplete versions only the
/// newest kMaxPendingVersions are kept. Throws ValueError for part >= parts, more than
/// kMaxParts parts or a part count that changed within a version.
template <class Part>
class PartCollector {
 public:
  std::optional<std::vector<Part>> Add(const Part& part) {
    if (part.parts == 0 || part.part >= part.parts || part.parts > kMaxParts) {
      throw ValueError("robot " + std::to_string(part.from_robot) + " version " +
                       std::to_string(part.version) + ": part " + std::to_string(part.part) +
                       " of " + std::to_string(part.parts) + " (at most " +
                       std::to_string(kMaxParts) + " parts)");
    }
    if (!pending_.count(part.version) && pending_.size() >= kMaxPendingVersions) {
      if (part.version < pending_.begin()->first) return std::nullopt;  // older than all kept
      pending_.erase(pending_.begin());
    }
    Pending& p = pending_[part.version];
    if (p.got.empty()) p.got.resize(part.parts);
    if (p.got.size() != part.parts) {
      throw ValueError("robot " + std::to_string(part.from_robot) + " version " +
                       std::to_string(part.version) + ": parts changed from " +
                       std::to_string(p.got.size()) + " to " + std::to_string(part.parts));
    }
    if (!p.got[part.part]) {
      p.got[part.part] = part;
      ++p.count;
    }
    if (p.count < p.got.size()) return std::nullopt;
    std::vector<Part> out;
    for (auto& g : p.got) out.push_back(std::move(*g));
    pending_.erase(part.version);
    return out;
  }
  /// Forgets the versions up to `version` (older than what the caller already holds).
  void DropUpTo(uint32_t version) {
    pending_.erase(pending_.begin(), pending_.upper_bound(version));
  }
  size_t pending_versions() const { return pending_.size(); }

 private:
  struct Pending {
    std::vector<std::optional<Part>> got;
    size_t count = 0;
  };
  std::map<uint32_t, Pending> pending_;
};

/// Collects a sender's condensed-graph parts into the newest complete condensed graph; an
/// older version than the newest complete one is dropped.
class CondensedAssembler {
 public:
  /// Adds one part; true when it completed a version newer than the last complete one. Throws
  /// ValueError for an inconsistent part (part >= parts, parts changed within a version, a
  /// factor that does not start at the gauge or whose ends are not from_robot's poses, a
  /// non-finite or non-symmetric-positive information).
  bool Add(const CondensedPart& part);
  /// The newest complete condensed graph (empty factors before the first).
  const CondensedGraph& latest() const { return latest_; }
  uint32_t latest_version() const { return latest_version_; }
  bool complete() const { return has_latest_; }

 private:
  PartCollector<CondensedPart> collector_;
  CondensedGraph latest_;
  uint32_t latest_version_ = 0;
  bool has_latest_ = false;
};

}  // namespace rendezvous::optimizer
