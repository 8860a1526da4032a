#include "ctap/model/geometry.hpp"

#include <gtest/gtest.h>

#include <fcl/narrowphase/distance.h>
#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <vector>

#include "ctap/model/obstacle.hpp"
#include "ctap/model/random.hpp"

namespace ctap {
namespace {

Vec3 random_point(Rng& rng, double r) {
  return {rng.uniform(-r, r), rng.uniform(-r, r), rng.uniform(-r, r)};
}

Aabb random_box(Rng& rng) {
  const Vec3 c = random_point(rng, 0.5);
  const Vec3 half(rng.uniform(0.05, 0.6), rng.uniform(0.05, 0.6), rng.uniform(0.05, 0.6));
  return {c - half, c + half};
}

// brute force: minimum over a fine sampling of the segment, refined by ternary search
double sampled_segment_box_distance(const Vec3& a, const Vec3& b, const Aabb& box) {
  double lo = 0.0, hi = 1.0;
  auto f = [&](double t) { return point_box_distance(a + t * (b - a), box); };
  for (int it = 0; it < 200; ++it) {
    const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
    if (f(m1) < f(m2))
      hi = m2;
    else
      lo = m1;
  }
  return f(0.5 * (lo + hi));
}

TEST(Geometry, PointBoxDistanceAndSign) {
  const Aabb box{{0, 0, 0}, {1, 2, 3}};
  EXPECT_DOUBLE_EQ(point_box_distance({2, 1, 1}, box), 1.0);
  EXPECT_DOUBLE_EQ(point_box_distance({2, 3, 1}, box), std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(point_box_distance({0.5, 1, 1}, box), 0.0);
  EXPECT_DOUBLE_EQ(point_box_signed_distance({0.5, 1, 1}, box), -0.5);
  EXPECT_DOUBLE_EQ(point_box_signed_distance({0.9, 1, 1}, box), -0.1 + 0.0 * 1e-16);
}

TEST(Geometry, SegmentBoxMatchesFclOnRandomPairs) {
  // the exact closed form against FCL's capsule-box distance (capsule radius added back)
  Rng rng(42);
  const double r = 1e-4;
  int compared = 0, intersecting = 0;
  for (int n = 0; n < 10000; ++n) {
    const Aabb box = random_box(rng);
    const Vec3 a = random_point(rng, 1.5), b = random_point(rng, 1.5);
    const double mine = segment_box_distance(a, b, box);

    fcl::Boxd fbox(box.hi - box.lo);
    fcl::Transform3d box_pose = fcl::Transform3d::Identity();
    box_pose.translation() = 0.5 * (box.lo + box.hi);
    const Vec3 axis = b - a;
    fcl::Capsuled cap(r, axis.norm());
    fcl::Transform3d cap_pose = fcl::Transform3d::Identity();
    cap_pose.linear() =
        Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), axis.normalized()).toRotationMatrix();
    cap_pose.translation() = 0.5 * (a + b);
    fcl::DistanceRequestd req;
    req.gjk_solver_type = fcl::GST_LIBCCD;
    req.distance_tolerance = 1e-10;
    fcl::DistanceResultd res;
    fcl::distance(&cap, cap_pose, &fbox, box_pose, req, res);
    const double theirs = std::max(0.0, res.min_distance + r);
    if (theirs <= r) ++intersecting;
    // FCL reports contact as a distance <= 0 (then r here); elsewhere to GJK's tolerance
    if (mine < 2 * r) {
      EXPECT_LT(theirs, 2 * r + 1e-5) << "pair " << n;
    } else {
      EXPECT_NEAR(mine, theirs, 1e-5) << "pair " << n;
    }
    ++compared;
  }
  EXPECT_EQ(compared, 10000);
  EXPECT_GT(intersecting, 100);  // the sample covers touching and crossing pairs too
}

TEST(Geometry, SegmentBoxMatchesDenseSampling) {
  Rng rng(7);
  for (int n = 0; n < 2000; ++n) {
    const Aabb box = random_box(rng);
    const Vec3 a = random_point(rng, 1.5), b = random_point(rng, 1.5);
    EXPECT_NEAR(segment_box_distance(a, b, box), sampled_segment_box_distance(a, b, box), 1e-9);
  }
}

TEST(Geometry, HullBoxDistanceOfAPointAndASegmentIsTheirs) {
  Rng rng(11);
  for (int n = 0; n < 2000; ++n) {
    const Aabb box = random_box(rng);
    const Vec3 ab[2] = {random_point(rng, 1.5), random_point(rng, 1.5)};
    EXPECT_NEAR(hull_box_distance(ab, 1, box), point_box_distance(ab[0], box), 1e-9);
    EXPECT_NEAR(hull_box_distance(ab, 2, box), segment_box_distance(ab[0], ab[1], box), 1e-9);
  }
}

// The distance between a hull and a box is the largest margin of a separating plane (duality):
// the direction returned attains it, no direction exceeds it, and points of the hull come close.
TEST(Geometry, HullBoxDistanceIsTheLargestSeparatingMargin) {
  Rng rng(12);
  auto margin = [](const std::vector<Vec3>& pts, const Aabb& box, const Vec3& d) {
    double m = std::numeric_limits<double>::infinity();
    for (const Vec3& e : pts) m = std::min(m, d.dot(e));
    return m - d.dot((d.array() > 0).select(box.hi, box.lo).matrix());
  };
  int apart = 0, meet = 0;
  for (int n = 0; n < 500; ++n) {
    const Aabb box = random_box(rng);
    std::vector<Vec3> pts(3 + n % 6);
    const Vec3 c = random_point(rng, 1.5);
    for (Vec3& p : pts) p = c + random_point(rng, 0.6);
    Vec3 dir = Vec3::Zero();
    const double d = hull_box_distance(pts.data(), static_cast<int>(pts.size()), box, &dir);
    double sampled = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 4000; ++k) {  // random convex combinations
      Eigen::VectorXd w(pts.size());
      for (int j = 0; j < w.size(); ++j) w[j] = std::pow(rng.uniform(0.0, 1.0), 4);
      Vec3 q = Vec3::Zero();
      for (size_t j = 0; j < pts.size(); ++j) q += w[j] / w.sum() * pts[j];
      const double qd = point_box_distance(q, box);
      EXPECT_GE(qd, d - 1e-9);
      sampled = std::min(sampled, qd);
    }
    for (const Vec3& p : pts) sampled = std::min(sampled, point_box_distance(p, box));
    EXPECT_LE(d, sampled + 1e-12);
    EXPECT_LE(sampled, d + 0.05);
    for (int k = 0; k < 200; ++k)
      EXPECT_LE(margin(pts, box, random_point(rng, 1.0).normalized()), d + 1e-9);
    if (d > 0.0) {
      ++apart;
      EXPECT_NEAR(dir.norm(), 1.0, 1e-12);
      EXPECT_NEAR(margin(pts, box, dir), d, 1e-9);
    } else {
      ++meet;
      EXPECT_LE(sampled, 0.05);
    }
  }
  EXPECT_GT(apart, 100);
  EXPECT_GT(meet, 20);
}

TEST(Geometry, SegmentThroughBoxHasZeroDistance) {
  const Aabb box{{-1, -1, -1}, {1, 1, 1}};
  EXPECT_DOUBLE_EQ(segment_box_distance({-2, 0, 0}, {2, 0, 0}, box), 0.0);
  EXPECT_TRUE(segment_crosses_box_interior({-2, 0, 0}, {2, 0, 0}, box, 1e-9));
  // along a face: touching, not crossing
  EXPECT_FALSE(segment_crosses_box_interior({-2, 1, 0}, {2, 1, 0}, box, 1e-9));
  EXPECT_NEAR(segment_box_distance({-2, 1.5, 0}, {2, 1.5, 0}, box), 0.5, 1e-15);
  // degenerate segment is a point
  EXPECT_NEAR(segment_box_distance({3, 0, 0}, {3, 0, 0}, box), 2.0, 1e-15);
}

TEST(Geometry, SegmentSegmentDistance) {
  EXPECT_NEAR(segment_segment_distance({0, 0, 0}, {1, 0, 0}, {0.5, 1, -1}, {0.5, 1, 1}), 1.0,
              1e-12);
  EXPECT_NEAR(segment_segment_distance({0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}), 1.0, 1e-12);
}

std::vector<std::array<int, 3>> box_faces() {
  // corners indexed by bits (x, y, z); two triangles per face
  return {{0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}, {0, 4, 5}, {0, 5, 1},
          {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};
}

TEST(Obstacle, ConvexMeshOfABoxMatchesTheCuboid) {
  const Obstacle cuboid = Obstacle::cuboid({0.2, -0.1, 0.0}, {0.4, 0.6, 0.8});
  std::vector<Vec3> corners;
  for (int i = 0; i < 8; ++i) {
    const Aabb& b = cuboid.bounds();
    corners.emplace_back(i & 1 ? b.hi.x() : b.lo.x(), i & 2 ? b.hi.y() : b.lo.y(),
                         i & 4 ? b.hi.z() : b.lo.z());
  }
  const Obstacle mesh = Obstacle::convex_mesh(corners, box_faces());
  EXPECT_EQ(mesh.halfspaces().A.rows(), 6);  // coplanar triangles merged
  Rng rng(3);
  for (int n = 0; n < 500; ++n) {
    const Vec3 a = random_point(rng, 1.5), b = random_point(rng, 1.5);
    EXPECT_NEAR(mesh.distance(a), cuboid.distance(a), 1e-6);
    const double dc = cuboid.distance(a, b);
    if (dc > 1e-3)
      EXPECT_NEAR(mesh.distance(a, b), dc, 1e-5);
    else
      EXPECT_LT(mesh.distance(a, b), 1e-3);
  }
  EXPECT_EQ(mesh.translated({1, 0, 0}).bounds().lo.x(), cuboid.bounds().lo.x() + 1);
}

TEST(Obstacle, NonConvexMeshIsRejected) {
  std::vector<Vec3> v{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.1, 0.1, 0.1}};
  // a face through the interior point makes the solid non-convex
  EXPECT_THROW(Obstacle::convex_mesh(v, {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 4}, {1, 3, 4}}),
               std::invalid_argument);
}

TEST(Obstacle, CuboidHalfspacesDescribeTheBox) {
  const Obstacle o = Obstacle::cuboid({0.45, -0.498, 0.0}, {0.4, 0.4, 0.8});
  const Halfspaces& h = o.halfspaces();
  EXPECT_TRUE(((h.A * Vec3(0.45, -0.498, 0.4) - h.b).array() < 0).all());
  EXPECT_FALSE(((h.A * Vec3(0.45, -0.498, 0.9) - h.b).array() < 0).all());
  EXPECT_NEAR(o.bounds().lo.x(), 0.25, 1e-15);
  EXPECT_NEAR(o.bounds().hi.z(), 0.8, 1e-15);
}

}  // namespace
}  // namespace ctap
