#include "bsgen/geometry/predicates.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace bsgen {

int orient2d_sign_exact(Vec2 a, Vec2 b, Vec2 c) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  return static_cast<int>(
      CGAL::orientation(Kernel::Point_2(a.x, a.y), Kernel::Point_2(b.x, b.y), Kernel::Point_2(c.x, c.y)));
}

} // namespace bsgen
