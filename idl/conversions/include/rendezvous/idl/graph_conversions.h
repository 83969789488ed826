// A robot's pose graph <-> LocalGraph_ (idl/team.idl), for the mapper and its optimizer.
// Include only from DDS .cpp files. The checked reader throws rendezvous::Error naming the
// sample and the field (non-finite or non-unit poses, factors to unknown variables, indefinite
// information, more than the limits below).
#pragma once

#include <rendezvous/msg/team.h>

#include <string>

#include "rendezvous/interfaces/pose_graph.h"

namespace rendezvous::idl {

inline constexpr size_t kMaxGraphVariables = 1000000;
inline constexpr size_t kMaxGraphFactors = 4000000;

msg::dds_::LocalGraph_ ToIdl(const PoseGraph& graph, uint32_t robot, uint32_t version,
                             uint64_t stamp_ns);
/// Every variable of the graph keeps its estimate (identity where it has none).
PoseGraph CheckedGraph(const msg::dds_::LocalGraph_& m);

}  // namespace rendezvous::idl
