#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "bsgen/core/error.hpp"
#include "bsgen/geometry/projection.hpp"
#include "bsgen/mesh/mesh_projection.hpp"

namespace bsgen {
namespace {

constexpr double kR = 6378206.4;

OceanMesh square_mesh(Vec2 lo, double side) {
  OceanMesh m;
  m.xy = {lo, lo + Vec2{side, 0}, lo + Vec2{side, side}, lo + Vec2{0, side}};
  m.depth = {1, 2, 3, 4};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

TEST(ProjectionTest, HandValueAtZeroCentre) {
  const CppProjection p; // λ0 = φ0 = 0
  const Vec2 xy = cpp_forward(p, {1.0, 1.0});
  EXPECT_NEAR(xy.x, kR * std::numbers::pi / 180.0, 1e-6);
  EXPECT_NEAR(xy.y, kR * std::numbers::pi / 180.0, 1e-6);
}

TEST(ProjectionTest, HandValueWithCentre) {
  const CppProjection p{-94.5, 29.0, kR};
  const Vec2 xy = cpp_forward(p, {-93.5, 30.0});
  EXPECT_NEAR(xy.x, kR * std::cos(29.0 * std::numbers::pi / 180.0) * std::numbers::pi / 180.0, 1e-6);
  EXPECT_NEAR(xy.y, kR * 30.0 * std::numbers::pi / 180.0, 1e-6);
}

TEST(ProjectionTest, RoundTripWithin1e9Degrees) {
  const CppProjection p{18.0, 39.0, kR};
  for (double lon = -180.0; lon <= 180.0; lon += 7.3)
    for (double lat = -89.0; lat <= 89.0; lat += 5.9) {
      const Vec2 back = cpp_inverse(p, cpp_forward(p, {lon, lat}));
      EXPECT_NEAR(back.x, lon, 1e-9);
      EXPECT_NEAR(back.y, lat, 1e-9);
    }
}

TEST(ProjectionTest, PoleCentreThrows) {
  EXPECT_THROW(cpp_forward(CppProjection{0.0, 90.0, kR}, {0, 0}), OptionError);
  EXPECT_THROW(cpp_inverse(CppProjection{0.0, -90.0, kR}, {0, 0}), OptionError);
}

TEST(ProjectionTest, LooksGeographicHeuristic) {
  EXPECT_TRUE(looks_geographic(square_mesh({-95.0, 28.0}, 0.5)));
  EXPECT_FALSE(looks_geographic(square_mesh({300000.0, 5e6}, 1000.0))); // UTM
  EXPECT_FALSE(looks_geographic(square_mesh({-2e6, 4e6}, 5000.0)));     // CPP metres
  EXPECT_FALSE(looks_geographic(square_mesh({0.0, 0.0}, 20.0)));        // mean edge ≥ 5 degrees
  EXPECT_FALSE(looks_geographic(OceanMesh{}));
  // A tiny metric mesh (< 90 m) looks geographic; a fort.15 ICS overrides the heuristic.
  const OceanMesh tiny = square_mesh({10.0, 10.0}, 1.0);
  EXPECT_TRUE(looks_geographic(tiny));
  EXPECT_FALSE(looks_geographic(tiny, 1));
  EXPECT_TRUE(looks_geographic(square_mesh({300000.0, 5e6}, 1000.0), 2));
  EXPECT_THROW(looks_geographic(tiny, 7), OptionError);
}

TEST(ProjectionTest, ProjectMeshWithCentreAndBack) {
  OceanMesh geo = square_mesh({-95.0, 28.0}, 1.0);
  geo.crs.kind = CoordinateKind::Geographic;
  const OceanMesh m = project_to_metres(geo, CppProjection{265.5, 29.0, kR}); // SLAM0 in [0,360)
  EXPECT_EQ(m.crs.kind, CoordinateKind::ProjectedCpp);
  EXPECT_TRUE(m.crs.centre_known);
  EXPECT_DOUBLE_EQ(m.crs.projection.lon0_deg, -94.5); // shifted to the mesh's branch
  EXPECT_NEAR(m.xy[0].x, -0.5 * kR * std::cos(29.0 * std::numbers::pi / 180.0) * std::numbers::pi / 180.0, 1e-6);
  EXPECT_EQ(m.triangles, geo.triangles);
  EXPECT_EQ(m.depth, geo.depth);
  EXPECT_GT(orient2d(m.xy[0], m.xy[1], m.xy[2]), 0.0); // orientation preserved
  const OceanMesh back = unproject(m);
  EXPECT_EQ(back.crs.kind, CoordinateKind::Geographic);
  for (std::size_t i = 0; i < geo.xy.size(); ++i) {
    EXPECT_NEAR(back.xy[i].x, geo.xy[i].x, 1e-9);
    EXPECT_NEAR(back.xy[i].y, geo.xy[i].y, 1e-9);
  }
  const auto pts = to_input_coordinates(m.crs, m.xy);
  EXPECT_NEAR(pts[2].x, -94.0, 1e-9);
  EXPECT_NEAR(pts[2].y, 29.0, 1e-9);
}

TEST(ProjectionTest, DefaultCentreIsBoundingBoxCentre) {
  OceanMesh geo = square_mesh({10.0, 40.0}, 2.0);
  geo.crs.kind = CoordinateKind::Geographic;
  const OceanMesh m = project_to_metres(geo, std::nullopt);
  EXPECT_FALSE(m.crs.centre_known);
  EXPECT_DOUBLE_EQ(m.crs.projection.lon0_deg, 11.0);
  EXPECT_DOUBLE_EQ(m.crs.projection.lat0_deg, 41.0);
  EXPECT_NEAR(m.xy[0].x, -m.xy[1].x, 1e-6); // symmetric about λ0
}

TEST(ProjectionTest, NonGeographicMeshUnchanged) {
  const OceanMesh cart = square_mesh({300000.0, 5e6}, 1000.0);
  const OceanMesh m = project_to_metres(cart, CppProjection{});
  EXPECT_EQ(m.crs.kind, CoordinateKind::Cartesian);
  EXPECT_EQ(m.xy, cart.xy);
  EXPECT_EQ(unproject(cart).xy, cart.xy);
  EXPECT_EQ(to_input_coordinates(cart.crs, cart.xy), cart.xy);
}

} // namespace
} // namespace bsgen
