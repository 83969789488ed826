// Dense indexing shared by the solvers: factor endpoints as variable indices, variable indices
// with the anchor removed, and a connectivity check.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "rendezvous/interfaces/pose_graph.h"

namespace rendezvous::optimizer {

/// (from, to) variable indices of every factor.
std::vector<std::pair<int, int>> FactorEndpoints(const PoseGraph& graph);

/// Column block of each variable when `anchor` is held fixed (-1 for the anchor).
std::vector<int> FreeBlockIndex(size_t num_variables, size_t anchor);

/// Couplings between free blocks for BlockSymmetricMatrix.
std::vector<std::pair<int, int>> FreeCouplings(const std::vector<std::pair<int, int>>& ends,
                                               const std::vector<int>& block);

/// Throws ProblemError naming the first unreachable variable when the graph is disconnected.
void RequireConnected(const PoseGraph& graph, const std::vector<std::pair<int, int>>& ends);

}  // namespace rendezvous::optimizer
