#include "bsgen/geometry/quad_shape.hpp"

namespace bsgen {

int valid_diagonal(const std::array<Vec2, 4>& q) {
  if (orient2d(q[0], q[1], q[2]) > 0.0 && orient2d(q[0], q[2], q[3]) > 0.0) return 0;
  if (orient2d(q[1], q[2], q[3]) > 0.0 && orient2d(q[1], q[3], q[0]) > 0.0) return 1;
  return -1;
}

bool is_simple_ccw_quad(const std::array<Vec2, 4>& q) { return valid_diagonal(q) != -1; }

bool is_convex(const std::array<Vec2, 4>& q) {
  for (int k = 0; k < 4; ++k)
    if (!(orient2d(q[(k + 3) % 4], q[k], q[(k + 1) % 4]) > 0.0)) return false;
  return true;
}

} // namespace bsgen
