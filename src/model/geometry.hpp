// Exact distance queries between points, segments and axis-aligned boxes.
#pragma once

#include <Eigen/Core>

namespace ctap {

using Vec3 = Eigen::Vector3d;

// An axis-aligned box given by its lower and upper corners.
struct Aabb {
  Vec3 lo = Vec3::Zero();
  Vec3 hi = Vec3::Zero();

  bool contains(const Vec3& p) const {
    return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
  }
  Aabb inflated(double r) const { return {lo.array() - r, hi.array() + r}; }
  Aabb inflated(const Vec3& r) const { return {lo - r, hi + r}; }
};

// Euclidean distance from a point to a box (0 inside).
double point_box_distance(const Vec3& p, const Aabb& box);

// Signed distance: positive outside, minus the depth to the nearest face inside.
double point_box_signed_distance(const Vec3& p, const Aabb& box);

// Exact Euclidean distance from the segment [a, b] to a box (0 when they meet). The squared
// distance along the segment is a convex piecewise quadratic whose pieces change where the segment
// crosses a face plane; each piece is minimised in closed form. `t_closest`, if given, receives the
// segment parameter in [0, 1] of a closest point.
double segment_box_distance(const Vec3& a, const Vec3& b, const Aabb& box,
                            double* t_closest = nullptr);

// Exact distance between the convex hull of `count` points and a box (0 when they meet), by
// Wolfe's minimum-norm-point algorithm on their Minkowski difference, whose vertices are the
// points minus the box's corners. When they are apart, `direction` (if given) receives the unit
// normal n of the separating plane of largest margin: min over the points of n . e minus max over
// the box of n . y equals the distance.
double hull_box_distance(const Vec3* pts, int count, const Aabb& box, Vec3* direction = nullptr);

// Whether the segment [a, b] passes through the open interior of the box shrunk by `eps`
// (touching a face, edge or corner does not count).
bool segment_crosses_box_interior(const Vec3& a, const Vec3& b, const Aabb& box, double eps);

// Distance between two segments [p0, p1] and [q0, q1].
double segment_segment_distance(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1);

}  // namespace ctap
