#include "model/geometry.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace ctap {

double point_box_distance(const Vec3& p, const Aabb& box) {
  const Vec3 d = (box.lo - p).cwiseMax(p - box.hi).cwiseMax(0.0);
  return d.norm();
}

double point_box_signed_distance(const Vec3& p, const Aabb& box) {
  if (!box.contains(p)) return point_box_distance(p, box);
  const Vec3 depth = (p - box.lo).cwiseMin(box.hi - p);
  return -depth.minCoeff();
}

double segment_box_distance(const Vec3& a, const Vec3& b, const Aabb& box, double* t_closest) {
  const Vec3 d = b - a;
  // breakpoints: where the segment crosses one of the six face planes
  std::array<double, 8> ts{};
  int n = 0;
  ts[n++] = 0.0;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0.0) continue;
    for (double plane : {box.lo[k], box.hi[k]}) {
      const double t = (plane - a[k]) / d[k];
      if (t > 0.0 && t < 1.0) ts[n++] = t;
    }
  }
  ts[n++] = 1.0;
  for (int i = 1; i < n; ++i)  // insertion sort of at most 8 values
    for (int k = i; k > 0 && ts[k] < ts[k - 1]; --k) std::swap(ts[k], ts[k - 1]);

  double best = std::numeric_limits<double>::infinity();
  double best_t = 0.0;
  for (int s = 0; s + 1 < n; ++s) {
    const double t0 = ts[s], t1 = ts[s + 1];
    const Vec3 mid = a + 0.5 * (t0 + t1) * d;
    // on this piece each axis is below, inside or above the slab: sum of (a_k + t d_k - bound)^2
    double qa = 0.0, qb = 0.0;
    for (int k = 0; k < 3; ++k) {
      double bound;
      if (mid[k] < box.lo[k]) {
        bound = box.lo[k];
      } else if (mid[k] > box.hi[k]) {
        bound = box.hi[k];
      } else {
        continue;
      }
      const double off = a[k] - bound;
      qa += d[k] * d[k];
      qb += 2.0 * off * d[k];
    }
    double t = t0;
    if (qa > 0.0) t = std::clamp(-qb / (2.0 * qa), t0, t1);
    const Vec3 q = a + t * d;
    const double dist = point_box_distance(q, box);
    if (dist < best) {
      best = dist;
      best_t = t;
    }
  }
  if (t_closest) *t_closest = best_t;
  return best;
}

bool segment_crosses_box_interior(const Vec3& a, const Vec3& b, const Aabb& box, double eps) {
  // slab clipping against the shrunk box, open intervals
  double t0 = 0.0, t1 = 1.0;
  const Vec3 d = b - a;
  for (int k = 0; k < 3; ++k) {
    const double lo = box.lo[k] + eps, hi = box.hi[k] - eps;
    if (lo >= hi) return false;
    if (std::abs(d[k]) < 1e-15) {
      if (a[k] <= lo || a[k] >= hi) return false;
      continue;
    }
    double ta = (lo - a[k]) / d[k], tb = (hi - a[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 >= t1) return false;
  }
  return true;
}

double segment_segment_distance(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
  // closest points of two segments (Ericson, Real-Time Collision Detection, 5.1.9)
  const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kEps = 1e-18;
  double s = 0.0, t = 0.0;
  if (a <= kEps && e <= kEps) return r.norm();
  if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > kEps ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p0 + s * d1) - (q0 + t * d2)).norm();
}

}  // namespace ctap
