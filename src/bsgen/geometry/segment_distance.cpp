#include "bsgen/geometry/segment_distance.hpp"

namespace bsgen {

SegmentProjection project_to_segment(Vec2 p, Vec2 a, Vec2 b) {
  SegmentProjection r;
  const Vec2 d = b - a;
  const double len2 = norm2(d);
  if (len2 > 0.0) r.t_raw = dot(p - a, d) / len2;
  if (r.t_raw <= 0.0) {
    r.t = 0.0;
    r.point = a;
  } else if (r.t_raw >= 1.0) {
    r.t = 1.0;
    r.point = b;
  } else {
    r.t = r.t_raw;
    r.point = a + d * r.t;
  }
  r.distance2 = norm2(p - r.point);
  return r;
}

double segment_distance2(Vec2 p, Vec2 a, Vec2 b) { return project_to_segment(p, a, b).distance2; }

double segment_distance(Vec2 p, Vec2 a, Vec2 b) { return std::sqrt(segment_distance2(p, a, b)); }

} // namespace bsgen
