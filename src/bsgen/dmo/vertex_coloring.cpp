#include "bsgen/dmo/vertex_coloring.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace bsgen {

namespace {

void check_graph(std::span<const int> offsets, std::span<const int> adjacency) {
  if (offsets.empty()) throw std::invalid_argument("vertex colouring: offsets must have n_vertices+1 entries");
  if (offsets.front() != 0 || static_cast<std::size_t>(offsets.back()) != adjacency.size())
    throw std::invalid_argument("vertex colouring: offsets do not span the adjacency array");
  for (std::size_t i = 0; i + 1 < offsets.size(); ++i)
    if (offsets[i + 1] < offsets[i]) throw std::invalid_argument("vertex colouring: offsets decrease");
  const int n = static_cast<int>(offsets.size()) - 1;
  for (int w : adjacency)
    if (w < 0 || w >= n)
      throw std::invalid_argument("vertex colouring: neighbour index " + std::to_string(w) + " outside [0, " +
                                  std::to_string(n) + ")");
}

} // namespace

VertexColoring coloring_from_labels(std::span<const int> labels) {
  VertexColoring out;
  out.color.assign(labels.begin(), labels.end());
  int n_colors = 0;
  for (int c : labels) {
    if (c < -1) throw std::invalid_argument("vertex colouring: label " + std::to_string(c) + " < -1");
    n_colors = std::max(n_colors, c + 1);
  }
  out.offsets.assign(n_colors + 1, 0);
  for (int c : labels)
    if (c >= 0) ++out.offsets[c + 1];
  for (int c = 0; c < n_colors; ++c)
    out.offsets[c + 1] += out.offsets[c];
  out.vertices.resize(out.offsets.back());
  std::vector<int> fill(out.offsets.begin(), out.offsets.end() - 1);
  // Ascending vertex order within a class falls out of the ascending scan.
  for (int v = 0; v < static_cast<int>(labels.size()); ++v)
    if (labels[v] >= 0) out.vertices[fill[labels[v]]++] = v;
  return out;
}

VertexColoring greedy_vertex_coloring(std::span<const int> offsets, std::span<const int> adjacency,
                                      std::span<const int> vertices) {
  // O(k log k + their rings) for k listed vertices, plus two arrays of n labels: the polish colours a few hundred
  // vertices of a 260,000-vertex grid twenty times.
  if (offsets.empty()) throw std::invalid_argument("vertex colouring: offsets must have n_vertices+1 entries");
  if (offsets.front() != 0 || static_cast<std::size_t>(offsets.back()) != adjacency.size())
    throw std::invalid_argument("vertex colouring: offsets do not span the adjacency array");
  const int n = static_cast<int>(offsets.size()) - 1;
  std::vector<int> order(vertices.begin(), vertices.end());
  for (int v : order)
    if (v < 0 || v >= n)
      throw std::invalid_argument("vertex colouring: vertex " + std::to_string(v) + " outside [0, " +
                                  std::to_string(n) + ")");
  std::sort(order.begin(), order.end());
  order.erase(std::unique(order.begin(), order.end()), order.end());
  for (int v : order) {
    if (offsets[v + 1] < offsets[v]) throw std::invalid_argument("vertex colouring: offsets decrease");
    for (int i = offsets[v]; i < offsets[v + 1]; ++i)
      if (adjacency[i] < 0 || adjacency[i] >= n)
        throw std::invalid_argument("vertex colouring: neighbour index " + std::to_string(adjacency[i]) +
                                    " outside [0, " + std::to_string(n) + ")");
  }
  VertexColoring out;
  out.color.assign(n, -1);
  std::vector<int>& labels = out.color;
  // stamp[c] == v marks colour c as taken by a neighbour of v; avoids clearing a bitmask per vertex.
  std::vector<int> stamp;
  for (int v : order) {
    for (int i = offsets[v]; i < offsets[v + 1]; ++i) {
      const int c = labels[adjacency[i]];
      if (c < 0 || adjacency[i] == v) continue;
      if (c >= static_cast<int>(stamp.size())) stamp.resize(c + 1, -1);
      stamp[c] = v;
    }
    int c = 0;
    while (c < static_cast<int>(stamp.size()) && stamp[c] == v)
      ++c;
    labels[v] = c;
  }
  // Classes in ascending vertex order, as coloring_from_labels groups them.
  int n_colors = 0;
  for (int v : order)
    n_colors = std::max(n_colors, labels[v] + 1);
  out.offsets.assign(n_colors + 1, 0);
  for (int v : order)
    ++out.offsets[labels[v] + 1];
  for (int c = 0; c < n_colors; ++c)
    out.offsets[c + 1] += out.offsets[c];
  out.vertices.resize(order.size());
  std::vector<int> fill(out.offsets.begin(), out.offsets.end() - 1);
  for (int v : order)
    out.vertices[fill[labels[v]]++] = v;
  return out;
}

bool is_proper_coloring(const VertexColoring& coloring, std::span<const int> offsets, std::span<const int> adjacency) {
  check_graph(offsets, adjacency);
  const int n = static_cast<int>(offsets.size()) - 1;
  if (static_cast<int>(coloring.color.size()) != n) return false;
  for (int c = 0; c < coloring.n_colors(); ++c)
    for (int v : coloring.color_class(c))
      if (v < 0 || v >= n || coloring.color[v] != c) return false;
  std::size_t labelled = 0;
  for (int v = 0; v < n; ++v) {
    const int c = coloring.color[v];
    if (c < 0) continue;
    ++labelled;
    for (int i = offsets[v]; i < offsets[v + 1]; ++i)
      if (adjacency[i] != v && coloring.color[adjacency[i]] == c) return false;
  }
  return labelled == coloring.vertices.size();
}

} // namespace bsgen
