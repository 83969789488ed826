#include "rendezvous/optimizer/condensed_messages.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <string>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::optimizer {

namespace {

// Running size of a classic CDR stream: each primitive aligned to its own size, counted from
// the first byte after the 4-byte encapsulation header (Fast CDR's rule).
class CdrSize {
 public:
  void Add(size_t size, size_t count = 1) {
    bytes_ = (bytes_ + size - 1) / size * size + size * count;
  }
  void NodeRef() {
    Add(4);  // robot_id
    Add(1);  // kind
    Add(8);  // index
  }
  size_t total() const { return 4 + bytes_; }

 private:
  size_t bytes_ = 0;
};

void Header(CdrSize* s) {
  s->Add(4, 3);  // robot_id, to_robot, version
  s->Add(2, 2);  // part, parts
}

void Factor(CdrSize* s) {
  s->NodeRef();
  s->NodeRef();
  s->Add(8, 3);   // position
  s->Add(8, 4);   // quaternion
  s->Add(8, 21);  // information
}

// The size of a condensed part with the first n factors.
size_t CondensedSize(size_t n) {
  CdrSize s;
  Header(&s);
  s.NodeRef();  // gauge
  s.Add(4);     // sequence length
  for (size_t k = 0; k < n; ++k) Factor(&s);
  return s.total();
}

size_t MatchedSize(size_t poses, size_t objects) {
  CdrSize s;
  Header(&s);
  s.Add(4);  // pose_indices length
  if (poses > 0) s.Add(8, poses);
  s.Add(4);  // object_indices length
  if (objects > 0) s.Add(8, objects);
  return s.total();
}

size_t MatchedSize(const std::vector<Key>& nodes) {
  size_t objects = 0;
  for (const Key& k : nodes) objects += k.kind == KeyKind::kObject;
  return MatchedSize(nodes.size() - objects, objects);
}

// How many items fit from a list, given the size of a message with n of them (monotone).
template <typename SizeFn>
size_t Fit(SizeFn size, size_t max_bytes, const char* what) {
  if (size(1) > max_bytes) {
    throw ValueError(std::string("message bound of ") + std::to_string(max_bytes) +
                     " bytes cannot hold one " + what + " (" + std::to_string(size(1)) + " bytes)");
  }
  size_t n = 1;
  while (size(n + 1) <= max_bytes) ++n;
  return n;
}

uint16_t PartCount(size_t items, size_t per_part) {
  const size_t parts = std::max<size_t>(1, (items + per_part - 1) / per_part);
  if (parts > 0xffff) throw ValueError("message needs " + std::to_string(parts) + " parts");
  return static_cast<uint16_t>(parts);
}

}  // namespace

size_t EncodedSize(const CondensedPart& part) { return CondensedSize(part.factors.size()); }
size_t EncodedSize(const MatchedNodesPart& part) { return MatchedSize(part.nodes); }

std::vector<CondensedPart> SplitCondensed(const CondensedGraph& graph, uint32_t to_robot,
                                          uint32_t version, size_t max_bytes) {
  const size_t per = Fit(CondensedSize, max_bytes, "condensed factor");
  const uint16_t parts = PartCount(graph.factors.size(), per);
  std::vector<CondensedPart> out(parts);
  for (uint16_t p = 0; p < parts; ++p) {
    CondensedPart& c = out[p];
    c.from_robot = graph.robot;
    c.to_robot = to_robot;
    c.version = version;
    c.part = p;
    c.parts = parts;
    c.gauge = graph.gauge;
    const size_t begin = p * per, end = std::min(graph.factors.size(), begin + per);
    if (begin < end) c.factors.assign(graph.factors.begin() + begin, graph.factors.begin() + end);
  }
  return out;
}

std::vector<MatchedNodesPart> SplitMatchedNodes(uint32_t from_robot, uint32_t to_robot,
                                                uint32_t version, const std::vector<Key>& nodes,
                                                size_t max_bytes) {
  // Greedy: a part takes nodes while its encoding stays within the bound (a pose and an object
  // index cost the same 8 bytes, but each kind's sequence has its own length field).
  if (MatchedSize(1, 1) > max_bytes) {
    throw ValueError("message bound of " + std::to_string(max_bytes) +
                     " bytes cannot hold one matched node");
  }
  std::vector<std::vector<Key>> lists(1);
  for (const Key& k : nodes) {
    lists.back().push_back(k);
    if (MatchedSize(lists.back()) > max_bytes) {
      lists.back().pop_back();
      lists.push_back({k});
    }
  }
  const uint16_t parts = PartCount(lists.size(), 1);
  std::vector<MatchedNodesPart> out(parts);
  for (uint16_t p = 0; p < parts; ++p) {
    MatchedNodesPart& m = out[p];
    m.from_robot = from_robot;
    m.to_robot = to_robot;
    m.version = version;
    m.part = p;
    m.parts = parts;
    m.nodes = std::move(lists[p]);
  }
  return out;
}

namespace {

void Validate(const CondensedPart& part) {
  const std::string where = "condensed graph from robot " + std::to_string(part.from_robot) +
                            " version " + std::to_string(part.version) + " part " +
                            std::to_string(part.part);
  if (part.parts == 0 || part.part >= part.parts) {
    throw ValueError(where + ": part " + std::to_string(part.part) + " of " +
                     std::to_string(part.parts));
  }
  if (part.gauge.robot_id != part.from_robot) {
    throw ValueError(where + ": gauge " + part.gauge.ToString() + " is not one of its variables");
  }
  for (size_t k = 0; k < part.factors.size(); ++k) {
    const RelativePoseFactor& f = part.factors[k];
    const std::string fk = where + " factor " + std::to_string(k);
    if (!(f.from == part.gauge)) throw ValueError(fk + ": does not start at the gauge");
    if (f.to.robot_id != part.from_robot) {
      throw ValueError(fk + ": " + f.to.ToString() + " is not one of the sender's variables");
    }
    if (!f.T_from_to.t.allFinite() || !f.T_from_to.R.allFinite()) {
      throw ValueError(fk + ": non-finite mean");
    }
    if (!f.information.allFinite() ||
        !(f.information - f.information.transpose()).isZero(1e-6 * (1 + f.information.norm()))) {
      throw ValueError(fk + ": information is not finite and symmetric");
    }
    const Eigen::LLT<Matrix6> llt(f.information);
    if (llt.info() != Eigen::Success)
      throw ValueError(fk + ": information is not positive definite");
  }
}

}  // namespace

bool CondensedAssembler::Add(const CondensedPart& part) {
  Validate(part);
  if (has_latest_ && part.version <= latest_version_) return false;
  const auto parts = collector_.Add(part);
  if (!parts) return false;
  latest_ = CondensedGraph{};
  latest_.robot = part.from_robot;
  latest_.gauge = part.gauge;
  for (const auto& g : *parts) {
    latest_.factors.insert(latest_.factors.end(), g.factors.begin(), g.factors.end());
  }
  latest_version_ = part.version;
  has_latest_ = true;
  collector_.DropUpTo(part.version);
  return true;
}

}  // namespace rendezvous::optimizer
