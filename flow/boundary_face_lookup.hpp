#pragma once
// The entry of FlowGeometry::boundary for (node, patch): the boundary dual-face list is sorted
// by (node, patch), so a binary search finds it. One lookup for the face-speed, swept-volume and
// grid-sensitivity loops, which walk surface faces and must find each owned corner's entry.
#include <algorithm>
#include <cstddef>
#include <optional>
#include <utility>

#include "flow/flow_geometry.hpp"

namespace rmdo::flow {

/// Index into g.boundary of (node, patch), or nothing when this rank does not own that entry.
inline std::optional<std::size_t> find_boundary_face(const FlowGeometry& g, Index node, int patch) {
  const auto it = std::lower_bound(g.boundary.begin(), g.boundary.end(), std::pair<Index, int>{node, patch},
                                   [](const BoundaryNodeFace& b, const std::pair<Index, int>& key) {
                                     return b.node != key.first ? b.node < key.first : b.patch < key.second;
                                   });
  if (it == g.boundary.end() || it->node != node || it->patch != patch) return std::nullopt;
  return static_cast<std::size_t>(it - g.boundary.begin());
}

}  // namespace rmdo::flow
