#pragma once
// 64-bit keys of mesh edges for sorting and hashing: (a, b) in that order, or the unordered pair.

#include <cstdint>
#include <utility>

namespace bsgen {

/// The key of the directed edge a → b (vertex indices ≥ 0).
inline std::uint64_t directed_key(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

/// The key of the undirected edge {a, b}: the same for (a, b) and (b, a).
inline std::uint64_t undirected_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return directed_key(a, b);
}

} // namespace bsgen
