#include "bsgen/geometry/segment_distance.hpp"

#include <cmath>

namespace bsgen {

double segment_distance(Vec2 p, Vec2 a, Vec2 b) { return std::sqrt(segment_distance2(p, a, b)); }

} // namespace bsgen
