#include "ctap/model/geometry.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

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

double hull_box_distance(const Vec3* pts, int count, const Aabb& box, Vec3* direction) {
  if (count <= 0) return std::numeric_limits<double>::infinity();
  // the vertex of the Minkowski difference (hull - box) that minimises x . v
  auto support = [&](const Vec3& x) {
    int best = 0;
    for (int j = 1; j < count; ++j)
      if (x.dot(pts[j]) < x.dot(pts[best])) best = j;
    return Vec3(pts[best] - (x.array() > 0).select(box.hi, box.lo).matrix());
  };
  double scale = 1.0;  // of the coordinates, for the tolerances
  for (int j = 0; j < count; ++j) scale = std::max(scale, pts[j].cwiseAbs().maxCoeff());
  scale = std::max({scale, box.lo.cwiseAbs().maxCoeff(), box.hi.cwiseAbs().maxCoeff()});
  const double tol = 1e-12 * scale * scale;
  // the corral: at most four affinely independent vertices in 3D, with convex weights
  std::array<Vec3, 5> S;
  std::array<double, 5> w{};
  int n = 1;
  S[0] = support(pts[0] - 0.5 * (box.lo + box.hi));  // any vertex
  w[0] = 1.0;
  Vec3 x = S[0];
  for (int major = 0; major < 64; ++major) {
    const Vec3 v = support(x);
    if (x.dot(x) - x.dot(v) <= tol) break;  // x is the minimum-norm point
    S[n] = v;
    w[n++] = 0.0;
    for (int minor = 0; minor < 8; ++minor) {
      // the minimum-norm point y = sum a_i S_i of the corral's affine hull (sum a_i = 1): the
      // bordered system [S^T S, 1; 1^T, 0] (a, -y . y) = (0, 1)
      using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 5, 5>;
      using SmallVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 5, 1>;
      Small K = Small::Zero(n + 1, n + 1);
      SmallVec rhs = SmallVec::Zero(n + 1);
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) K(i, j) = S[i].dot(S[j]);
        K(i, n) = K(n, i) = 1.0;
      }
      rhs[n] = 1.0;
      const SmallVec a = K.partialPivLu().solve(rhs);
      bool inside = true;
      for (int i = 0; i < n; ++i) inside = inside && a[i] > 1e-14;
      if (inside) {
        for (int i = 0; i < n; ++i) w[i] = a[i];
        break;
      }
      // move from w towards a until a weight reaches zero, and drop the vertices at zero
      double theta = 1.0;
      for (int i = 0; i < n; ++i)
        if (a[i] <= 1e-14 && w[i] - a[i] > 0.0) theta = std::min(theta, w[i] / (w[i] - a[i]));
      for (int i = 0; i < n; ++i) w[i] = theta * a[i] + (1.0 - theta) * w[i];
      int kept = 0;
      for (int i = 0; i < n; ++i)
        if (w[i] > 1e-14) {
          S[kept] = S[i];
          w[kept++] = w[i];
        }
      n = std::max(kept, 1);
    }
    x.setZero();
    double total = 0.0;
    for (int i = 0; i < n; ++i) total += w[i];
    for (int i = 0; i < n; ++i) x += (w[i] / total) * S[i];
    if (n == 4) break;  // the origin is inside: they meet
  }
  const double d = n == 4 ? 0.0 : x.norm();
  if (d <= 1e-9 * scale) return 0.0;
  if (direction) *direction = x / d;
  return d;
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
