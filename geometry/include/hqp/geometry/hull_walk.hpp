#pragma once
// The vertices of a convex hull in increasing order of a linear function, from the lowest one,
// visiting only as many as the caller needs (best-first search on the hull's vertex graph).
//
// Why it is exact: on a convex polytope, for any level c the vertices with m.v <= c induce a
// connected subgraph of the vertex graph (from each of them a path of non-increasing m.v leads
// to the lowest vertex, as in the simplex method). So the lowest vertex not yet visited is always
// a neighbour of a visited one, and popping the lowest vertex of the frontier visits the vertices
// in increasing order. Exact ties may come out in another order than a sort by index.
//
// Why it exists: the damper rows need a few vertices of each body of a pair near a plane (its
// closest feature, and the guest's vertices closest to the host's plane). Scanning every vertex
// cost three passes over 100-360 vertices per pair (TALOS) in each pass of the collision process.
#include <Eigen/Core>
#include <algorithm>
#include <functional>
#include <utility>
#include <vector>

#include "hqp/geometry/collision_model.hpp"

namespace hqp::geometry {

/// Extreme vertex of a hull along d (in the hull's frame): steepest ascent on the vertex graph
/// from `start`. On a convex polytope a vertex with no strictly better neighbour is a global
/// maximum. The support function of the narrow phase, and walkHullUpwards' descent.
inline int extremeVertex(const HullGraph& g, const Eigen::Vector3d& d, int start) {
  int v = start;
  double best = d.dot(g.vertices[v]);
  for (bool moved = true; moved;) {
    moved = false;
    const int end = g.offsets[v + 1];
    int next = v;
    for (int k = g.offsets[v]; k < end; ++k) {
      const int n = g.neighbors[k];
      const double value = d.dot(g.vertices[n]);
      if (value > best) best = value, next = n, moved = true;
    }
    v = next;
  }
  return v;
}

/// Scratch of walkHullUpwards: no allocation once reserved for the largest hull.
struct HullWalk {
  std::vector<unsigned> mark;                 ///< mark[v] == stamp: v entered the frontier in this walk
  unsigned stamp = 0;
  std::vector<std::pair<double, int>> heap;  ///< the frontier, a min-heap on (value, vertex)
  void reserve(std::size_t max_vertices) {
    mark.assign(max_vertices, 0);
    heap.reserve(max_vertices);
  }
};

/// Calls visit(vertex, m.v) for the vertices of g in increasing order of m.v, from the lowest,
/// until visit returns false or every vertex was visited. The lowest vertex is found by descent
/// on the graph from `start` (a warm start: e.g. the body's last support vertex). Returns that
/// lowest vertex. `w` must be reserved for g's vertex count.
template <typename Visit>
int walkHullUpwards(const HullGraph& g, const Eigen::Vector3d& m, int start, HullWalk& w, Visit&& visit) {
  const int nv = static_cast<int>(g.vertices.size());
  if (nv == 0) return -1;
  const int low = extremeVertex(g, -m, (start >= 0 && start < nv) ? start : 0);
  const double low_value = m.dot(g.vertices[low]);
  if (++w.stamp == 0) {  // the stamp wrapped: every mark could match again
    std::fill(w.mark.begin(), w.mark.end(), 0u);
    w.stamp = 1;
  }
  auto& heap = w.heap;
  heap.clear();
  const auto later = std::greater<std::pair<double, int>>();  // min-heap
  heap.emplace_back(low_value, low);
  w.mark[low] = w.stamp;
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), later);
    const auto [value, v] = heap.back();
    heap.pop_back();
    if (!visit(v, value)) break;
    for (int k = g.offsets[v]; k < g.offsets[v + 1]; ++k) {
      const int n = g.neighbors[k];
      if (w.mark[n] == w.stamp) continue;
      w.mark[n] = w.stamp;
      heap.emplace_back(m.dot(g.vertices[n]), n);
      std::push_heap(heap.begin(), heap.end(), later);
    }
  }
  return low;
}

}  // namespace hqp::geometry
