#include "bsgen/examples/example_domains.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <nanoflann.hpp>

#include "bsgen/core/error.hpp"
#include "bsgen/examples/barrier_domain.hpp"
#include "bsgen/examples/cgal_mesher.hpp"
#include "bsgen/geometry/point_in_polygon.hpp"

namespace bsgen {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxTriangles = 5e6;

/// Estimated triangles of a mesh with edge length h on area A: equilateral triangles have area √3/4·h², and the
/// refinement (longest edge ≤ h) produces somewhat smaller ones on average.
constexpr double kTrianglesPerUnit = 2.0 * 2.31;

std::string fmt_num(double x) {
  std::ostringstream s;
  s.precision(4);
  s << x;
  return s.str();
}

void refuse_if_too_many(const std::string& name, double size, double estimate) {
  if (estimate > kMaxTriangles)
    throw OptionError("example '" + name + "': size " + fmt_num(size) + " m would give about " + fmt_num(estimate) +
                      " triangles (limit " + fmt_num(kMaxTriangles) + ")");
}

/// Resolves size_m (0 = default) and rejects negative, non-finite and too coarse sizes.
double resolve_size(const std::string& name, double size_m, double def, double max_size) {
  if (!std::isfinite(size_m) || size_m < 0.0)
    throw OptionError("example '" + name + "': size must be a positive number of metres (0 = default), got " +
                      fmt_num(size_m));
  const double h = size_m == 0.0 ? def : size_m;
  if (h > max_size)
    throw OptionError("example '" + name + "': size " + fmt_num(h) + " m is too coarse for the domain (at most " +
                      fmt_num(max_size) + " m)");
  return h;
}

// ---------------------------------------------------------------------------------------------------------------------
// Harbour

OceanMesh make_harbour(double size_m) {
  using G = HarbourGeometry;
  const double h = resolve_size("harbour", size_m, G::default_size, 30000.0);
  const double area = 0.25 * kPi * (G::outer_radius * G::outer_radius - G::inner_radius * G::inner_radius);
  refuse_if_too_many("harbour", h, kTrianglesPerUnit * area / (h * h));

  DomainPolygon poly;
  std::vector<double> arc_radius; // per edge: 0 = straight, else the arc it discretises
  auto add = [&](Vec2 p, BoundaryKind k, double r) {
    poly.points.push_back(p);
    poly.edge_kinds.push_back(k);
    arc_radius.push_back(r);
  };
  const int n_r = std::max(1, static_cast<int>(std::ceil((G::outer_radius - G::inner_radius) / h)));
  const int n_o = std::max(2, static_cast<int>(std::ceil(0.5 * kPi * G::outer_radius / h)));
  const int n_i = std::max(2, static_cast<int>(std::ceil(0.5 * kPi * G::inner_radius / h)));
  const double dr = (G::outer_radius - G::inner_radius) / n_r;
  auto on_arc = [](double r, double theta) {
    return theta == 0.0         ? Vec2{r, 0.0}
           : theta == 0.5 * kPi ? Vec2{0.0, r}
                                : Vec2{r * std::cos(theta), r * std::sin(theta)};
  };
  for (int k = 0; k < n_r; ++k)
    add({G::inner_radius + k * dr, 0.0}, BoundaryKind::Land, 0.0);
  for (int k = 0; k < n_o; ++k)
    add(on_arc(G::outer_radius, k * 0.5 * kPi / n_o), BoundaryKind::OpenSea, G::outer_radius);
  for (int k = 0; k < n_r; ++k)
    add({0.0, G::outer_radius - k * dr}, BoundaryKind::Land, 0.0);
  for (int k = 0; k < n_i; ++k)
    add(on_arc(G::inner_radius, 0.5 * kPi - k * 0.5 * kPi / n_i), BoundaryKind::Land, G::inner_radius);
  poly.curve = [arc_radius](Vec2 p, std::size_t e) {
    const double r = arc_radius[e];
    return r > 0.0 ? p * (r / norm(p)) : p;
  };

  PolygonDomain dom;
  dom.outer = std::move(poly);
  dom.size = [h](Vec2) { return h; };
  dom.depth = [](Vec2 p) { return G::inner_depth * norm2(p) / (G::inner_radius * G::inner_radius); };
  dom.title = "harbour: Lynch & Gray quarter annulus, h = " + fmt_num(h) + " m";
  MesherOptions mo;
  mo.max_triangles = static_cast<std::size_t>(kMaxTriangles);
  return mesh_polygon_domain(dom, mo);
}

// ---------------------------------------------------------------------------------------------------------------------
// Archipelago

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// Deterministic uniform value in [−1, 1] for a key (no RNG state, so refining the coast keeps its coarse shape).
double hash_signed(std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t d) {
  const std::uint64_t h = splitmix64(splitmix64(splitmix64(splitmix64(a) ^ b) ^ c) ^ d);
  return static_cast<double>(h >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

/// Sequential uniform draws in [lo, hi] from a hashed stream.
struct Stream {
  std::uint64_t key;
  std::uint64_t n = 0;
  double uniform(double lo, double hi) { return lo + (hi - lo) * 0.5 * (hash_signed(key, n++, 17, 29) + 1.0); }
};

struct PointCloud {
  std::vector<Vec2> pts;
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return d == 0 ? pts[i].x : pts[i].y; }
  template <class B> bool kdtree_get_bbox(B&) const { return false; }
};
using KdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointCloud>, PointCloud, 2, std::uint32_t>;

// Base rectangle of the water (the coast is displaced from it).
constexpr double kXw = 12000.0, kXe = 200000.0, kYs = 10000.0, kYn = 140000.0;
constexpr double kGrade = 0.4;        // dh/dd of the size function
constexpr double kOffshore = 15000.0; // h cap at f = 1
constexpr double kStraitSize = 600.0; // h in the strait at f = 1
constexpr double kLargeHalfWidth = 15000.0, kLargeHeight = 11000.0;
constexpr double kMediumRadius[3] = {2500.0, 3500.0, 5000.0};
constexpr double kSmallRadius[3] = {500.0, 750.0, 1000.0};

/// Size and depth fields; shared by the size/depth std::functions of the domain.
struct Fields {
  double f = 1.0;
  double strait_x0 = 0, strait_x1 = 0, strait_y0 = 0, strait_w = 0;
  struct Feature {
    Vec2 c;
    double reach; // distance from c where the feature's own size applies
    double h;     // unscaled
  };
  std::vector<Feature> small; // islands whose own size is below the coast size
  PointCloud cloud;           // land vertices
  std::unique_ptr<KdTree> tree;

  double land_distance(Vec2 x) const {
    if (!tree) return std::numeric_limits<double>::infinity();
    std::uint32_t idx = 0;
    double d2 = 0.0;
    const double q[2] = {x.x, x.y};
    tree->knnSearch(q, 1, &idx, &d2);
    return std::sqrt(d2);
  }
  // Everything below is the unscaled field ĥ; h = f·ĥ, so the triangle count scales as 1/f².
  /// ĥ of the local features (offshore cap, strait, small islands), without the mainland/land-distance term.
  double features(Vec2 x) const {
    const double dx = std::max({strait_x0 - x.x, 0.0, x.x - strait_x1});
    const double dy = std::max({strait_y0 - x.y, 0.0, x.y - (strait_y0 + strait_w)});
    double h = std::min(kOffshore, kStraitSize + kGrade * std::hypot(dx, dy));
    for (const auto& s : small)
      h = std::min(h, s.h + kGrade * std::max(0.0, distance(x, s.c) - s.reach));
    return h;
  }
  /// h on a land polygon (d = 0 there); an upper bound of h near land.
  double size_no_land(Vec2 x) const { return f * std::min(ArchipelagoLayout::default_size, features(x)); }
  double size(Vec2 x) const {
    return f * std::min(ArchipelagoLayout::default_size + kGrade * land_distance(x), features(x));
  }
  double depth(Vec2 x) const { return std::min(250.0, 5.0 + 0.035 * std::pow(land_distance(x), 0.8)); }
};

/// One side of the mainland coast: base line a→b, offset along `normal` by a 1D midpoint-displacement function that
/// is pinned to 0 at the ends and on `pinned` (u-intervals), with |offset| ≤ 0.5·(distance to a pinned place), which
/// keeps corners and the strait's coast straight and the sides from crossing each other. Returns the points from a
/// (inclusive) to b (exclusive).
std::vector<Vec2> coast_side(Vec2 a, Vec2 b, Vec2 normal, std::uint64_t key,
                             std::vector<std::pair<double, double>> pinned, const Fields& fields) {
  const double L = distance(a, b);
  const Vec2 dir = (b - a) / L;
  pinned.push_back({0.0, 0.0});
  pinned.push_back({L, L});
  auto pin_dist = [&](double u) {
    double d = std::numeric_limits<double>::infinity();
    for (auto [u0, u1] : pinned)
      d = std::min(d, std::max({u0 - u, 0.0, u - u1}));
    return d;
  };
  const double amp0 = 0.05 * L;
  std::vector<Vec2> out;
  auto point = [&](double u, double o) { return a + u * dir + o * normal; };
  // Depth-first so that points come out in order; the hash key (level, index) makes the shape resolution-independent.
  struct Item {
    double ua, oa, ub, ob;
    int level;
    std::uint64_t index;
  };
  std::vector<Item> stack{{0.0, 0.0, L, 0.0, 0, 0}};
  while (!stack.empty()) {
    const Item it = stack.back();
    stack.pop_back();
    const double um = 0.5 * (it.ua + it.ub);
    const double avg = 0.5 * (it.oa + it.ob);
    if (it.ub - it.ua <= fields.size_no_land(point(um, avg)) || it.level > 40) {
      out.push_back(point(it.ua, it.oa));
      continue;
    }
    const double lim = 0.5 * pin_dist(um);
    const double om =
        std::clamp(avg + amp0 * std::ldexp(1.0, -it.level) * hash_signed(key, it.level, it.index, 7), -lim, lim);
    stack.push_back({um, om, it.ub, it.ob, it.level + 1, 2 * it.index + 1});
    stack.push_back({it.ua, it.oa, um, om, it.level + 1, 2 * it.index});
  }
  return out;
}

/// Places n points on a dense closed (or open) polyline so that ∫ds/h between them is equal.
std::vector<Vec2> equidistribute(const std::vector<Vec2>& dense, bool closed, const std::function<double(Vec2)>& h,
                                 int min_points) {
  const std::size_t m = dense.size();
  const std::size_t segs = closed ? m : m - 1;
  std::vector<double> acc{0.0};
  for (std::size_t i = 0; i < segs; ++i) {
    const Vec2 p = dense[i], q = dense[(i + 1) % m];
    acc.push_back(acc.back() + distance(p, q) / h(midpoint(p, q)));
  }
  const int n = std::max(min_points, static_cast<int>(std::ceil(acc.back())));
  std::vector<Vec2> out;
  std::size_t j = 0;
  for (int k = 0; k < n; ++k) {
    const double t = acc.back() * k / n;
    while (j + 1 < acc.size() && acc[j + 1] < t)
      ++j;
    const Vec2 p = dense[j], q = dense[(j + 1) % m];
    const double w = acc[j + 1] > acc[j] ? (t - acc[j]) / (acc[j + 1] - acc[j]) : 0.0;
    out.push_back(p + w * (q - p));
  }
  return out;
}

/// Star-shaped island: radius r·(1 + Σ a_k cos(kθ + φ_k)), |Σ| ≤ 0.154.
std::vector<Vec2> blob(Vec2 c, double r, Stream& rng, const Fields& fields) {
  double a[6], phi[6];
  for (int k = 2; k <= 5; ++k)
    a[k] = rng.uniform(0.0, 0.12 / k), phi[k] = rng.uniform(0.0, 2.0 * kPi);
  std::vector<Vec2> dense;
  for (int j = 0; j < 720; ++j) {
    const double t = 2.0 * kPi * j / 720;
    double rho = 1.0;
    for (int k = 2; k <= 5; ++k)
      rho += a[k] * std::cos(k * t + phi[k]);
    dense.push_back(c + r * rho * Vec2{std::cos(t), std::sin(t)});
  }
  return equidistribute(
      dense, true, [&](Vec2 x) { return fields.size_no_land(x); }, 10);
}

/// The large island: a noisy half-ellipse over a flat south side at y = yf (the strait's north wall).
std::vector<Vec2> large_island(double cx, double yf, Stream& rng, const Fields& fields) {
  double a[6], phi[6];
  for (int k = 2; k <= 5; ++k)
    a[k] = rng.uniform(0.0, 0.12 / k), phi[k] = rng.uniform(0.0, 2.0 * kPi);
  std::vector<Vec2> dense;
  for (int j = 0; j <= 720; ++j) {
    const double t = kPi * j / 720;
    double rho = 1.0;
    for (int k = 2; k <= 5; ++k)
      rho += std::sin(t) * a[k] * std::cos(k * t + phi[k]);
    dense.push_back({cx + kLargeHalfWidth * rho * std::cos(t), yf + kLargeHeight * rho * std::sin(t)});
  }
  dense.back() = {cx - kLargeHalfWidth, yf};
  auto h = [&](Vec2 x) { return fields.size_no_land(x); };
  std::vector<Vec2> out = equidistribute(dense, false, h, 8); // east end … (west end excluded)
  const std::vector<Vec2> flat{{cx - kLargeHalfWidth, yf}, {cx + kLargeHalfWidth, yf}};
  const std::vector<Vec2> bottom = equidistribute(flat, false, h, 2); // west end … (east end excluded)
  out.insert(out.end(), bottom.begin(), bottom.end());
  return out;
}

double point_segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double l2 = norm2(ab);
  const double t = l2 > 0.0 ? std::clamp(dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
  return distance(p, a + t * ab);
}

/// True when every vertex of A is at least 2·h(midpoint) from polygon B and vice versa (B closed or not).
bool clear_of(const std::vector<Vec2>& A, const std::vector<Vec2>& B, const Fields& fields) {
  auto one_way = [&](const std::vector<Vec2>& P, const std::vector<Vec2>& Q) {
    for (Vec2 p : P) {
      double best = std::numeric_limits<double>::infinity();
      Vec2 at = p;
      for (std::size_t j = 0; j < Q.size(); ++j) {
        const Vec2 a = Q[j], b = Q[(j + 1) % Q.size()];
        const double d = point_segment_distance(p, a, b);
        if (d < best) best = d, at = a;
      }
      if (best < 2.0 * fields.size_no_land(midpoint(p, at)) * (1.0 - 1e-9)) return false;
    }
    return true;
  };
  return one_way(A, B) && one_way(B, A);
}

struct Archipelago {
  ArchipelagoLayout layout;
  std::shared_ptr<Fields> fields;
};

/// One draw of the layout; returns false when a clearance check fails.
bool draw_archipelago(unsigned seed, unsigned draw, double f, Archipelago& out) {
  ArchipelagoLayout L;
  L.seed = seed;
  L.draw = draw;
  L.scale = f;
  L.coast_size = f * ArchipelagoLayout::default_size;
  L.offshore_size = f * kOffshore;
  L.strait_size = f * kStraitSize;
  L.strait_width = 3.0 * L.strait_size;
  auto F = std::make_shared<Fields>();
  F->f = f;
  Stream rng{splitmix64((static_cast<std::uint64_t>(seed) << 32) ^ draw ^ 0xa5c3ULL)};

  const double cx = rng.uniform(60000.0, 140000.0);
  L.strait_x0 = cx - kLargeHalfWidth;
  L.strait_x1 = cx + kLargeHalfWidth;
  L.strait_y0 = kYs;
  F->strait_x0 = L.strait_x0;
  F->strait_x1 = L.strait_x1;
  F->strait_y0 = L.strait_y0;
  F->strait_w = L.strait_width;

  // Island centres and radii first (they enter the size field), polygons after.
  struct Spec {
    IslandClass cls;
    Vec2 c;
    double r;
  };
  std::vector<Spec> specs{{IslandClass::Large, {cx, kYs + L.strait_width}, kLargeHalfWidth}};
  auto far_enough = [&](Vec2 c, double r) {
    for (const auto& s : specs) {
      const double rs = s.cls == IslandClass::Large ? kLargeHalfWidth + kLargeHeight : s.r;
      if (distance(c, s.c) < 1.2 * (r + rs) + 4.0 * L.coast_size) return false;
    }
    return true;
  };
  auto place = [&](IslandClass cls, double r) {
    for (int tries = 0; tries < 200; ++tries) {
      const Vec2 c{rng.uniform(40000.0, 175000.0), rng.uniform(40000.0, 118000.0)};
      if (far_enough(c, r)) {
        specs.push_back({cls, c, r});
        return true;
      }
    }
    return false;
  };
  for (double r : kMediumRadius)
    if (!place(IslandClass::Medium, r)) return false;
  for (double r : kSmallRadius)
    if (!place(IslandClass::Small, r)) return false;
  for (const auto& s : specs)
    if (std::min(ArchipelagoLayout::default_size, 0.6 * s.r) < ArchipelagoLayout::default_size)
      F->small.push_back({s.c, 1.3 * s.r, 0.6 * s.r});

  // Mainland coast: south (west→east, pinned along the strait), north (east→west), west (north→south).
  const std::uint64_t ckey = splitmix64(rng.key ^ 0x51deULL);
  const double pin_margin = 5000.0;
  const std::vector<Vec2> south = coast_side({kXw, kYs}, {kXe, kYs}, {0, 1}, ckey + 1,
                                             {{L.strait_x0 - pin_margin - kXw, L.strait_x1 + pin_margin - kXw}}, *F);
  const std::vector<Vec2> north = coast_side({kXe, kYn}, {kXw, kYn}, {0, -1}, ckey + 2, {}, *F);
  const std::vector<Vec2> west = coast_side({kXw, kYn}, {kXw, kYs}, {1, 0}, ckey + 3, {}, *F);

  for (const auto& s : specs) {
    ArchipelagoIsland isl;
    isl.cls = s.cls;
    isl.radius = s.r;
    isl.polygon = s.cls == IslandClass::Large ? large_island(cx, s.c.y, rng, *F) : blob(s.c, s.r, rng, *F);
    for (Vec2 p : isl.polygon)
      isl.box.add(p);
    isl.centre = midpoint(isl.box.lo, isl.box.hi);
    L.islands.push_back(std::move(isl));
  }

  // Land distance for the full size field and the depth.
  for (const auto* side : {&south, &north, &west})
    F->cloud.pts.insert(F->cloud.pts.end(), side->begin(), side->end());
  F->cloud.pts.push_back({kXw, kYs}); // the closing corner
  for (const auto& isl : L.islands)
    F->cloud.pts.insert(F->cloud.pts.end(), isl.polygon.begin(), isl.polygon.end());
  F->tree = std::make_unique<KdTree>(2, F->cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));

  // Open sea side, discretised by the full size field.
  std::vector<Vec2> dense;
  for (int j = 0; j <= 2000; ++j)
    dense.push_back({kXe, kYs + (kYn - kYs) * j / 2000.0});
  const std::vector<Vec2> east = equidistribute(
      dense, false, [&](Vec2 x) { return F->size(x); }, 2);
  L.open_sea_y0 = kYs;
  L.open_sea_y1 = kYn;

  for (Vec2 p : south)
    L.outer.push_back(p), L.outer_open.push_back(false);
  for (Vec2 p : east)
    L.outer.push_back(p), L.outer_open.push_back(true);
  for (Vec2 p : north)
    L.outer.push_back(p), L.outer_open.push_back(false);
  for (Vec2 p : west)
    L.outer.push_back(p), L.outer_open.push_back(false);

  // Clearances: islands inside the water, ≥ 2 local sizes from the mainland, the open sea and each other. The strait
  // passes this too (its width is 3 local sizes).
  for (std::size_t i = 0; i < L.islands.size(); ++i) {
    if (!point_in_polygon(L.islands[i].polygon.front(), L.outer)) return false;
    if (!clear_of(L.islands[i].polygon, L.outer, *F)) return false;
    for (std::size_t j = 0; j < i; ++j)
      if (!clear_of(L.islands[i].polygon, L.islands[j].polygon, *F)) return false;
  }
  out.layout = std::move(L);
  out.fields = std::move(F);
  return true;
}

Archipelago build_archipelago(unsigned seed, double size_m) {
  const double def = ArchipelagoLayout::default_size;
  const double h = resolve_size("archipelago", size_m, def, 1.5 * def); // coarser: islands and strait no longer fit
  const double f = h / def;
  // Estimate at f = 1 (offshore area, graded coastal band ∫dd/(s+g·d)² = 1/(g·s) per metre of coast, the strait),
  // then ∝ 1/f².
  const double area = (kXe - kXw) * (kYn - kYs);
  const double coast = 1.1 * (2.0 * (kXe - kXw) + (kYn - kYs)) + 2.0 * kPi * 30000.0;
  // The small islands' finer neighbourhoods add about 30 % (measured: ≈5 300 triangles at f = 1, estimate ≈5 300).
  const double est1 = 1.3 * kTrianglesPerUnit *
                      (area / (kOffshore * kOffshore) + coast / (kGrade * def) +
                       2.0 * kLargeHalfWidth * 3.0 * kStraitSize / (kStraitSize * kStraitSize));
  refuse_if_too_many("archipelago", h, est1 / (f * f));
  Archipelago a;
  for (unsigned draw = 0; draw < 1000; ++draw)
    if (draw_archipelago(seed, draw, f, a)) return a;
  throw std::logic_error("archipelago: no valid layout in 1000 draws");
}

OceanMesh make_archipelago(unsigned seed, double size_m) {
  Archipelago a = build_archipelago(seed, size_m);
  const ArchipelagoLayout& L = a.layout;
  PolygonDomain dom;
  dom.outer.points = L.outer;
  for (bool open : L.outer_open)
    dom.outer.edge_kinds.push_back(open ? BoundaryKind::OpenSea : BoundaryKind::Land);
  for (const auto& isl : L.islands) {
    DomainPolygon p;
    p.points = isl.polygon;
    p.edge_kinds.assign(p.points.size(), BoundaryKind::Island);
    dom.islands.push_back(std::move(p));
  }
  std::shared_ptr<const Fields> F = a.fields;
  dom.size = [F](Vec2 x) { return F->size(x); };
  dom.depth = [F](Vec2 x) { return F->depth(x); };
  dom.title = "archipelago: seed " + std::to_string(seed) + ", coast size " + fmt_num(L.coast_size) + " m";
  MesherOptions mo;
  mo.max_triangles = static_cast<std::size_t>(kMaxTriangles);
  return mesh_polygon_domain(dom, mo);
}

// ---------------------------------------------------------------------------------------------------------------------
// Inlet

double smoothstep(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

OceanMesh make_inlet(double size_m) {
  using G = InletGeometry;
  const double h = resolve_size("inlet", size_m, G::default_size, 250.0);
  const double f = h / G::default_size;
  refuse_if_too_many("inlet", h, 3000.0 / (f * f));
  const double xs = G::shelf_half_width, ys = G::shelf_length, xi = G::inlet_half_width, yi = -G::inlet_length;
  const double xb = G::bay_half_width, yb = yi - G::bay_length;
  DomainPolygon poly;
  // Counter-clockwise from the bay's south-west corner; the offshore side is the open sea.
  poly.points = {{-xb, yb}, {xb, yb},  {xb, yi},   {xi, yi},   {xi, 0.0}, {xs, 0.0},
                 {xs, ys},  {-xs, ys}, {-xs, 0.0}, {-xi, 0.0}, {-xi, yi}, {-xb, yi}};
  poly.edge_kinds.assign(poly.points.size(), BoundaryKind::Land);
  poly.edge_kinds[6] = BoundaryKind::OpenSea;
  PolygonDomain dom;
  dom.outer = std::move(poly);
  // Fine in the inlet, growing with the distance from its axis (x = 0, y ∈ [yi, 0]).
  dom.size = [h, yi](Vec2 p) {
    const double dy = p.y > 0.0 ? p.y : p.y < yi ? yi - p.y : 0.0;
    const double d = std::hypot(std::max(0.0, std::abs(p.x) - G::inlet_half_width), dy);
    return std::min(8.0 * h, h + 0.3 * d);
  };
  dom.depth = [](Vec2 p) { return G::depth(p.x, p.y); };
  dom.title = "inlet: shelf, 300 m inlet and back bay, h = " + fmt_num(h) + " m";
  MesherOptions mo;
  mo.max_triangles = static_cast<std::size_t>(kMaxTriangles);
  return mesh_polygon_domain(dom, mo);
}

} // namespace

double InletGeometry::depth(double x, double y) {
  // The channel's cross profile: 1 m at its walls, 4 m from 50 m inside them; 1 m (the barrier) beyond.
  const double channel = 1.0 + 3.0 * smoothstep((inlet_half_width - std::abs(x)) / 50.0);
  const double shelf = 3.0 + 9.0 * std::min(1.0, std::max(0.0, y) / shelf_length), bay = 2.0;
  if (y >= 0.0) return std::max(shelf, channel * std::exp(-y / 300.0));
  if (y <= -inlet_length) return std::max(bay, channel * std::exp((y + inlet_length) / 300.0));
  // In the inlet the channel's shallow sides deepen to the shelf's and the bay's depth over its last 200 m.
  return std::max(
      {channel, 3.0 * std::max(0.0, 1.0 + y / 200.0), bay * std::max(0.0, 1.0 - (y + inlet_length) / 200.0)});
}

std::vector<std::string> example_names() { return {"archipelago", "barrier", "harbour", "inlet"}; }

OceanMesh make_example(const ExampleOptions& opt) {
  if (opt.name == "harbour") return make_harbour(opt.size_m);
  if (opt.name == "inlet") return make_inlet(opt.size_m);
  if (opt.name == "archipelago") return make_archipelago(opt.seed, opt.size_m);
  if (opt.name == "barrier") return make_barrier(opt.size_m);
  std::string known;
  for (const auto& n : example_names())
    known += (known.empty() ? "" : ", ") + n;
  throw OptionError("unknown example '" + opt.name + "' (known: " + known + ")");
}

ArchipelagoLayout describe_archipelago(unsigned seed, double size_m) { return build_archipelago(seed, size_m).layout; }

} // namespace bsgen
