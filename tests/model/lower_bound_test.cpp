#include "ctap/model/lower_bound.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ctap {
namespace {

TEST(LowerBound, StraightLineWhenNothingIsInTheWay) {
  const std::vector<Obstacle> obs{Obstacle::cuboid({0, 2, 0}, {0.2, 0.2, 0.5})};
  const PathBound b = path_length_lower_bound({-1, 0, 0.5}, {1, 0, 0.5}, obs, 0.08);
  EXPECT_DOUBLE_EQ(b.length, 2.0);
  EXPECT_EQ(b.path.size(), 2u);
}

// Around a tall square prism the geodesic is planar: tangent, arc, straight side, arc, tangent
// around the rounded square of the inflated obstacle.
double analytic_around_rounded_square(double d, double h, double c) {
  const double sx = -d, sy = 0.0, cx = -h, cy = h;
  const double dist = std::hypot(cx - sx, cy - sy);
  const double tangent = std::sqrt(dist * dist - c * c);
  const double alpha = std::atan2(cy - sy, cx - sx), beta = std::asin(c / dist);
  const double tx = sx + tangent * std::cos(alpha + beta),
               ty = sy + tangent * std::sin(alpha + beta);
  const double arc = std::acos(((ty - cy) / c));  // from the tangent point up to the top
  (void)tx;
  return 2.0 * (tangent + c * arc) + 2.0 * h;
}

TEST(LowerBound, MatchesTheGeodesicAroundATallPrism) {
  const double h = 0.25, c = 0.08, d = 1.0;
  const std::vector<Obstacle> obs{Obstacle::cuboid({0, 0, 0}, {2 * h, 2 * h, 2.9})};
  const PathBound b = path_length_lower_bound({-d, 0, 1.0}, {d, 0, 1.0}, obs, c);
  const double exact = analytic_around_rounded_square(d, h, c);
  // a lower bound (inscribed polyhedra), tight to the chord error of 45-degree facets
  EXPECT_LE(b.length, exact + 1e-4);
  EXPECT_GE(b.length, exact - 6e-3);
  EXPECT_GT(b.length, 2 * d + 0.05);
  EXPECT_GE(b.path.size(), 3u);
}

TEST(LowerBound, NeverLongerThanAFeasibleDetour) {
  // the real-world case: a hand-made path around the corner keeping 0.1 m clearance
  const std::vector<Obstacle> obs{Obstacle::cuboid({0.45, -0.498, 0.0}, {0.4, 0.4, 0.8})};
  const Vec3 s(0, 0, 0.5), t(0.9, -1.096, 0.853);
  const PathBound b = path_length_lower_bound(s, t, obs, 0.08);
  const Vec3 corner(0.75 + 0.01, -0.198 + 0.01, 0.7);
  const double detour = (corner - s).norm() + (t - corner).norm();
  EXPECT_LE(b.length, detour);
  EXPECT_GT(b.length, (t - s).norm());
}

TEST(LowerBound, ConvexMeshObstacleIsAvoided) {
  std::vector<Vec3> v{{-0.2, -0.2, 0}, {0.2, -0.2, 0}, {0.2, 0.2, 0}, {-0.2, 0.2, 0}, {0, 0, 2.5}};
  const Obstacle pyramid =
      Obstacle::convex_mesh(v, {{0, 1, 2}, {0, 2, 3}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}});
  const PathBound b = path_length_lower_bound({-1, 0, 0.5}, {1, 0, 0.5}, {pyramid}, 0.08);
  EXPECT_GT(b.length, 2.0 + 1e-3);
}

}  // namespace
}  // namespace ctap
