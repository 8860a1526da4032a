#include "ctap/model/statics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace ctap {

Matrix3X cable_directions(const RobotParams& robot, const Vec3& platform,
                          const std::vector<Vec3>& aerial) {
  const int na = robot.n_aerial(), m = robot.n_cables();
  Matrix3X W(3, m);
  for (int i = 0; i < na; ++i) W.col(i) = (aerial[i] - platform).normalized();
  for (int j = 0; j < robot.n_ground(); ++j)
    W.col(na + j) = (robot.ground_anchors[j] - platform).normalized();
  return W;
}

namespace {

constexpr double kTol = 1e-9;

double slack_of(const Eigen::VectorXd& t, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  return std::min((t - lo).minCoeff(), (hi - t).minCoeff());
}

// null vector of a 3 x 4 matrix by cofactors: n_k = (-1)^k det(W without column k)
Eigen::Vector4d null_vector_3x4(const Eigen::Matrix<double, 3, 4>& W) {
  Eigen::Vector4d n;
  for (int k = 0; k < 4; ++k) {
    Eigen::Matrix3d M;
    for (int c = 0, col = 0; c < 4; ++c)
      if (c != k) M.col(col++) = W.col(c);
    n[k] = ((k % 2) ? -1.0 : 1.0) * M.determinant();
  }
  return n;
}

// The vertices with three free cables (W of full rank: the cables do not lie in a plane), in
// fixed-size arithmetic, for five or more cables: this runs at every quasi-static step of such a
// team, 20 choices of the free cables times 8 bound patterns for six. Each vertex is appended to
// `flat` (m values) unless one within 1e-9 is there already, with its free cables and their
// directions' inverse in `bases` (when given); returns the number of vertices.
int rank3_vertices(const Matrix3X& W, const Vec3& f, const Eigen::VectorXd& lo,
                   const Eigen::VectorXd& hi, std::vector<double>& flat,
                   TensionVertices* bases = nullptr) {
  const int m = static_cast<int>(W.cols());
  flat.clear();
  std::vector<int> pick(m, 0);
  std::fill(pick.end() - 3, pick.end(), 1);
  int free_idx[3];
  std::vector<int> fixed_idx(m);
  Eigen::VectorXd t(m);
  Matrix3X G(3, m - 3);
  auto add = [&](const Eigen::Matrix3d& inv) {
    for (size_t v = 0; v < flat.size(); v += m)
      if ((Eigen::Map<const Eigen::VectorXd>(&flat[v], m) - t).norm() < 1e-9) return;
    flat.insert(flat.end(), t.data(), t.data() + m);
    if (bases) {
      bases->free.push_back({free_idx[0], free_idx[1], free_idx[2]});
      bases->inverse.push_back(inv);
    }
  };
  do {
    int nf = 0, nfix = 0;
    for (int k = 0; k < m; ++k) (pick[k] ? free_idx[nf++] : fixed_idx[nfix++]) = k;
    Eigen::Matrix3d Wf;
    for (int c = 0; c < 3; ++c) Wf.col(c) = W.col(free_idx[c]);
    // unit columns: a determinant this small is three cables in a plane
    Eigen::Matrix3d inv;
    bool invertible = false;
    Wf.computeInverseWithCheck(inv, invertible, 1e-12);
    if (!invertible) continue;
    // the free tensions inv (f - the fixed cables' forces), the fixed cables stepped through
    // their bound patterns in Gray-code order (one cable changes bound per step)
    Vec3 tf = inv * f;
    for (int c = 0; c < nfix; ++c) {
      const int k = fixed_idx[c];
      G.col(c) = inv * W.col(k);
      t[k] = lo[k];
      tf -= G.col(c) * lo[k];
    }
    for (long step = 0; step < (1L << nfix); ++step) {
      if (step > 0) {
        const int c = __builtin_ctzl(static_cast<unsigned long>(step));
        const int k = fixed_idx[c];
        const double to = t[k] == lo[k] ? hi[k] : lo[k];
        tf -= G.col(c) * (to - t[k]);
        t[k] = to;
      }
      bool inside = true;
      for (int c = 0; c < 3 && inside; ++c) {
        const int k = free_idx[c];
        inside = tf[c] >= lo[k] - kTol && tf[c] <= hi[k] + kTol;
      }
      if (!inside) continue;
      for (int c = 0; c < 3; ++c) t[free_idx[c]] = tf[c];
      add(inv);
    }
  } while (std::next_permutation(pick.begin(), pick.end()));
  return static_cast<int>(flat.size()) / m;
}

bool rank3_fast_path(const Matrix3X& W) {
  return W.cols() >= 5 && Eigen::FullPivLU<Matrix3X>(W).setThreshold(1e-10).rank() == 3;
}

}  // namespace

bool tension_vertices(const Matrix3X& W, const Vec3& f, const Eigen::VectorXd& lo,
                      const Eigen::VectorXd& hi, TensionVertices& out) {
  out.m = static_cast<int>(W.cols());
  out.t.clear();
  out.free.clear();
  out.inverse.clear();
  if (!rank3_fast_path(W)) return false;
  rank3_vertices(W, f, lo, hi, out.t, &out);
  return true;
}

std::vector<Eigen::VectorXd> tension_polytope_vertices(const Matrix3X& W, const Vec3& f,
                                                       const Eigen::VectorXd& lo,
                                                       const Eigen::VectorXd& hi) {
  const int m = static_cast<int>(W.cols());
  const int r = static_cast<int>(Eigen::FullPivLU<Matrix3X>(W).setThreshold(1e-10).rank());
  std::vector<Eigen::VectorXd> vertices;
  if (r == 0) return vertices;
  if (r == 3 && m >= 5) {  // (rank3_fast_path)
    std::vector<double> flat;
    const int count = rank3_vertices(W, f, lo, hi, flat);
    for (int v = 0; v < count; ++v)
      vertices.push_back(Eigen::Map<const Eigen::VectorXd>(&flat[size_t(v) * m], m));
    return vertices;
  }
  // choose r free cables (columns of full rank); the others sit at a bound
  std::vector<int> pick(m, 0);
  std::fill(pick.end() - r, pick.end(), 1);
  std::vector<int> free_idx, fixed_idx;
  Eigen::MatrixXd Wf(3, r);
  Eigen::VectorXd t(m), tf(r);
  do {
    free_idx.clear();
    fixed_idx.clear();
    for (int k = 0; k < m; ++k) (pick[k] ? free_idx : fixed_idx).push_back(k);
    for (int c = 0; c < r; ++c) Wf.col(c) = W.col(free_idx[c]);
    // (constructed from the matrix, not preallocated: Eigen's (rows, cols) constructor, exported
    // from this library, would stand in for the one OMPL's JacobiSVD calls)
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Wf);
    if (qr.rank() < r) continue;
    const int nfix = m - r;
    for (long mask = 0; mask < (1L << nfix); ++mask) {
      Vec3 rhs = f;
      for (int c = 0; c < nfix; ++c) {
        const int k = fixed_idx[c];
        t[k] = (mask >> c) & 1 ? hi[k] : lo[k];
        rhs -= W.col(k) * t[k];
      }
      tf = qr.solve(rhs);
      if ((Wf * tf - rhs).norm() > kTol * (1.0 + rhs.norm())) continue;
      bool inside = true;
      for (int c = 0; c < r; ++c) {
        const int k = free_idx[c];
        t[k] = tf[c];
        if (t[k] < lo[k] - kTol || t[k] > hi[k] + kTol) inside = false;
      }
      if (!inside) continue;
      bool seen = false;
      for (const auto& v : vertices) seen = seen || (v - t).norm() < 1e-9;
      if (!seen) vertices.push_back(t);
    }
  } while (std::next_permutation(pick.begin(), pick.end()));
  return vertices;
}

TensionSegment tension_segment(const Eigen::Matrix<double, 3, 4>& W, double weight,
                               const Eigen::Vector4d& lo, const Eigen::Vector4d& hi) {
  TensionSegment seg;
  const Eigen::Matrix3d G = W * W.transpose();
  const double det = G.determinant();
  if (std::abs(det) <= 1e-10) return seg;
  seg.valid = true;
  // the least-norm tensions W^T G^-1 f, f = (0, 0, weight): G^-1 f is weight times G^-1's last
  // column, its cofactors over det (G symmetric)
  const Vec3 y = (weight / det) * Vec3(G(0, 1) * G(1, 2) - G(0, 2) * G(1, 1),
                                       G(0, 2) * G(0, 1) - G(0, 0) * G(1, 2),
                                       G(0, 0) * G(1, 1) - G(0, 1) * G(0, 1));
  seg.t0 = W.transpose() * y;
  seg.n = null_vector_3x4(W).normalized();
  seg.lambda_lo = -std::numeric_limits<double>::infinity();
  seg.lambda_hi = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 4; ++k) {
    const double nk = seg.n[k], tk = seg.t0[k];
    if (std::abs(nk) < 1e-12) {
      if (tk < lo[k] - kTol || tk > hi[k] + kTol) {  // this cable's tension cannot change
        seg.lambda_lo = std::numeric_limits<double>::infinity();
        seg.lambda_hi = -std::numeric_limits<double>::infinity();
      }
      continue;
    }
    double a = (lo[k] - tk) / nk, b = (hi[k] - tk) / nk;
    if (a > b) std::swap(a, b);
    seg.lambda_lo = std::max(seg.lambda_lo, a);
    seg.lambda_hi = std::min(seg.lambda_hi, b);
  }
  return seg;
}

TensionSolution solve_tensions(const Matrix3X& W, double weight, const Eigen::VectorXd& lo,
                               const Eigen::VectorXd& hi) {
  TensionSolution s;
  const Vec3 f(0.0, 0.0, weight);
  const Eigen::VectorXd mid = 0.5 * (lo + hi);
  if (W.cols() == 4) {
    const TensionSegment seg = tension_segment(W, weight, lo, hi);
    if (seg.valid) {
      s.closed_form = true;
      s.t0 = seg.t0;
      s.null_vector = seg.n;
      s.lambda_lo = seg.lambda_lo;
      s.lambda_hi = seg.lambda_hi;
      s.feasible = seg.feasible();
      if (s.feasible) {
        // closest to mid-range on the feasible segment (n has unit length)
        const double lam = std::clamp(seg.n.dot(mid - seg.t0), seg.lambda_lo, seg.lambda_hi);
        s.tensions = s.t0 + lam * s.null_vector;
        s.slack = slack_of(s.tensions, lo, hi);
      }
      return s;
    }
  }
  // the vertex centroid is feasible (convexity)
  Eigen::VectorXd c = Eigen::VectorXd::Zero(W.cols());
  int count = 0;
  if (rank3_fast_path(W)) {
    thread_local std::vector<double> flat;
    count = rank3_vertices(W, f, lo, hi, flat);
    for (int v = 0; v < count; ++v)
      c += Eigen::Map<const Eigen::VectorXd>(&flat[size_t(v) * W.cols()], W.cols());
  } else {
    const auto vertices = tension_polytope_vertices(W, f, lo, hi);
    count = static_cast<int>(vertices.size());
    for (const auto& v : vertices) c += v;
  }
  if (count == 0) return s;
  s.feasible = true;
  s.tensions = c / static_cast<double>(count);
  s.slack = slack_of(s.tensions, lo, hi);
  return s;
}

TensionSolution solve_tensions(const RobotParams& robot, const Vec3& platform,
                               const std::vector<Vec3>& aerial) {
  return solve_tensions_within(robot, platform, aerial, 1.0);
}

TensionSolution solve_tensions_within(const RobotParams& robot, const Vec3& platform,
                                      const std::vector<Vec3>& aerial, double fraction) {
  const int m = robot.n_cables();
  Eigen::VectorXd lo = Eigen::VectorXd::Constant(m, robot.tension_min), hi(m);
  for (int k = 0; k < m; ++k) hi[k] = std::max(robot.tension_min, fraction * robot.tension_max(k));
  return solve_tensions(cable_directions(robot, platform, aerial), robot.weight(), lo, hi);
}

namespace {

struct Sphere {
  Vec3 c;
  double r;
};

void add_lowest_on_circle(const Sphere& s1, const Sphere& s2, std::vector<Vec3>& out) {
  const Vec3 d = s2.c - s1.c;
  const double dist = d.norm();
  if (dist < 1e-12 || dist > s1.r + s2.r || dist < std::abs(s1.r - s2.r)) return;
  const Vec3 u = d / dist;
  const double a = (s1.r * s1.r - s2.r * s2.r + dist * dist) / (2.0 * dist);
  const double h = std::sqrt(std::max(0.0, s1.r * s1.r - a * a));
  const Vec3 q = s1.c + a * u;
  Vec3 w = -Vec3::UnitZ() + u.z() * u;  // -e_z projected onto the circle's plane
  if (w.norm() < 1e-12) w = u.unitOrthogonal();
  out.push_back(q + h * w.normalized());
}

void add_three_sphere_points(const Sphere& s1, const Sphere& s2, const Sphere& s3,
                             std::vector<Vec3>& out) {
  // trilateration in the frame of the three centres
  const Vec3 d12 = s2.c - s1.c;
  const double d = d12.norm();
  if (d < 1e-12) return;
  const Vec3 ex = d12 / d;
  const Vec3 d13 = s3.c - s1.c;
  const double i = ex.dot(d13);
  Vec3 ey = d13 - i * ex;
  const double ey_n = ey.norm();
  if (ey_n < 1e-10) return;  // collinear centres
  ey /= ey_n;
  const Vec3 ez = ex.cross(ey);
  const double j = ey.dot(d13);
  const double x = (s1.r * s1.r - s2.r * s2.r + d * d) / (2 * d);
  const double y = (s1.r * s1.r - s3.r * s3.r + i * i + j * j) / (2 * j) - (i / j) * x;
  const double z2 = s1.r * s1.r - x * x - y * y;
  if (z2 < -1e-12) return;
  const double z = std::sqrt(std::max(0.0, z2));
  const Vec3 base = s1.c + x * ex + y * ey;
  out.push_back(base + z * ez);
  out.push_back(base - z * ez);
}

}  // namespace

ForwardStatics forward_statics(const RobotParams& robot, const std::vector<Vec3>& aerial,
                               const std::vector<double>& winch_lengths) {
  const int na = robot.n_aerial(), m = robot.n_cables();
  std::vector<Sphere> spheres;
  for (int i = 0; i < na; ++i) spheres.push_back({aerial[i], robot.aerial_cable_lengths[i]});
  for (int j = 0; j < robot.n_ground(); ++j)
    spheres.push_back({robot.ground_anchors[j], winch_lengths[j]});

  std::vector<Vec3> candidates;
  for (int a = 0; a < m; ++a) {
    candidates.push_back(spheres[a].c - spheres[a].r * Vec3::UnitZ());
    for (int b = a + 1; b < m; ++b) {
      add_lowest_on_circle(spheres[a], spheres[b], candidates);
      for (int c = b + 1; c < m; ++c)
        add_three_sphere_points(spheres[a], spheres[b], spheres[c], candidates);
    }
  }
  ForwardStatics fs;
  const double feas_tol = 1e-9;
  double best_z = std::numeric_limits<double>::infinity();
  for (const Vec3& p : candidates) {
    bool ok = true;
    for (const Sphere& s : spheres) ok = ok && (p - s.c).norm() <= s.r + feas_tol;
    if (ok && p.z() < best_z) {
      best_z = p.z();
      fs.platform = p;
      fs.feasible = true;
    }
  }
  if (!fs.feasible) return fs;

  // tensions: non-negative multipliers of the active (taut) cables balancing the weight
  const double active_tol = 1e-7;
  std::vector<int> active;
  fs.taut.assign(m, false);
  for (int k = 0; k < m; ++k)
    if ((fs.platform - spheres[k].c).norm() >= spheres[k].r - active_tol) {
      active.push_back(k);
      fs.taut[k] = true;
    }
  fs.tensions = Eigen::VectorXd::Zero(m);
  const int na_act = static_cast<int>(active.size());
  Matrix3X Wa(3, na_act);
  Eigen::VectorXd lo(na_act), hi(na_act);
  for (int c = 0; c < na_act; ++c) {
    Wa.col(c) = (spheres[active[c]].c - fs.platform).normalized();
    lo[c] = 0.0;
    hi[c] = robot.tension_max(active[c]);
  }
  TensionSolution ts = solve_tensions(Wa, robot.weight(), lo, hi);
  if (!ts.feasible) {
    // equilibrium exists (KKT) but not within the rated maxima: drop the upper bounds
    for (int c = 0; c < na_act; ++c) hi[c] = 10.0 * robot.tension_max(active[c]);
    ts = solve_tensions(Wa, robot.weight(), lo, hi);
  }
  if (!ts.feasible) {
    fs.feasible = false;
    return fs;
  }
  for (int c = 0; c < na_act; ++c) fs.tensions[active[c]] = std::max(0.0, ts.tensions[c]);
  return fs;
}

double winch_tension(const RobotParams& robot, double length, double rate_error, double command,
                     double feedforward) {
  const double raw =
      feedforward + robot.winch_stiffness * (length - command) + robot.winch_damping * rate_error;
  return std::clamp(raw, robot.tension_min, robot.tension_max_ground);
}

double winch_give_way(const RobotParams& robot, double length, double command, double feedforward) {
  const double k = robot.winch_stiffness;
  const double raw = feedforward + k * (length - command);
  if (raw > robot.tension_max_ground) return length - (robot.tension_max_ground - feedforward) / k;
  if (raw < robot.tension_min) return length - (robot.tension_min - feedforward) / k;
  return command;
}

std::vector<double> start_winch_feedforward(const RobotParams& robot, const Vec3& start,
                                            const std::vector<Vec3>& start_aerial) {
  const TensionSolution ts = solve_tensions(robot, start, start_aerial);
  std::vector<double> ff(robot.n_ground(), robot.tension_min);
  for (int j = 0; j < robot.n_ground() && ts.feasible; ++j)
    ff[j] = ts.tensions[robot.n_aerial() + j];
  return ff;
}

namespace {

// Energy of a winch cable of length `s + command` relative to `command`: an antiderivative of the
// clamped law in s (continuous, derivative = the tension).
double winch_energy(const RobotParams& r, double s, double feedforward) {
  const double k = r.winch_stiffness;
  const double s_lo = (r.tension_min - feedforward) / k,
               s_hi = (r.tension_max_ground - feedforward) / k;
  auto quad = [&](double x) { return feedforward * x + 0.5 * k * x * x; };
  if (s <= s_lo) return quad(s_lo) + r.tension_min * (s - s_lo);
  if (s >= s_hi) return quad(s_hi) + r.tension_max_ground * (s - s_hi);
  return quad(s);
}

// A radial term phi(|p - c|) with phi' = force, phi'' = stiffness.
void add_radial(PlatformEnergy& e, const Vec3& d, double length, double force, double stiffness) {
  if (length < 1e-12) return;
  const Vec3 u = d / length;
  e.gradient += force * u;
  e.hessian += stiffness * u * u.transpose() +
               (force / length) * (Eigen::Matrix3d::Identity() - u * u.transpose());
}

}  // namespace

PlatformEnergy platform_energy(const RobotParams& r, const std::vector<Vec3>& aerial,
                               const std::vector<double>& command, const std::vector<double>& ff,
                               const Vec3& p) {
  PlatformEnergy e;
  e.value = r.weight() * p.z();
  e.gradient.z() = r.weight();
  for (int i = 0; i < r.n_aerial(); ++i) {
    const Vec3 d = p - aerial[i];
    const double len = d.norm(), stretch = len - r.aerial_cable_lengths[i];
    if (stretch <= 0.0) continue;
    e.value += 0.5 * kAerialCableStiffness * stretch * stretch;
    add_radial(e, d, len, kAerialCableStiffness * stretch, kAerialCableStiffness);
  }
  for (int j = 0; j < r.n_ground(); ++j) {
    const Vec3 d = p - r.ground_anchors[j];
    const double len = d.norm(), s = len - command[j];
    e.value += winch_energy(r, s, ff[j]);
    const double raw = ff[j] + r.winch_stiffness * s;
    const bool in_range = raw > r.tension_min && raw < r.tension_max_ground;
    add_radial(e, d, len, winch_tension(r, len, 0.0, command[j], ff[j]),
               in_range ? r.winch_stiffness : 0.0);
  }
  return e;
}

WinchStatics winch_statics(const RobotParams& robot, const std::vector<Vec3>& aerial,
                           const std::vector<double>& winch_commands,
                           const std::vector<double>& feedforward, const Vec3& guess) {
  WinchStatics ws;
  Vec3 p = guess;
  PlatformEnergy e = platform_energy(robot, aerial, winch_commands, feedforward, p);
  const double tol = 1e-8 * (1.0 + robot.weight());  // [N] force balance
  int it = 0;
  for (; it < 200 && e.gradient.norm() > tol; ++it) {
    // Newton step (a little regularised where the energy is flat), backtracking on the energy
    Vec3 step = -(e.hessian + 1e-9 * Eigen::Matrix3d::Identity()).ldlt().solve(e.gradient);
    if (!step.allFinite() || step.dot(e.gradient) >= 0.0)
      step = -e.gradient / (1.0 + e.hessian.norm());
    // where every cable is slack the energy is flat but for gravity and Newton's step has no
    // bound (UAVs alone, each cable exactly at its length): at most kMaxStep of it
    constexpr double kMaxStep = 0.1;  // [m]
    if (step.norm() > kMaxStep) step *= kMaxStep / step.norm();
    double a = 1.0;
    PlatformEnergy next;
    bool descended = false;
    for (int ls = 0; ls < 40 && !descended; ++ls) {
      next = platform_energy(robot, aerial, winch_commands, feedforward, p + a * step);
      descended = next.value <= e.value + 1e-4 * a * step.dot(e.gradient);
      if (!descended) a *= 0.5;
    }
    if (!descended || (a * step).norm() < 1e-14) break;
    p += a * step;
    e = next;
  }
  ws.platform = p;
  ws.iterations = it;
  ws.residual = e.gradient.norm();
  const int na = robot.n_aerial();
  ws.tensions = Eigen::VectorXd::Zero(robot.n_cables());
  ws.taut.assign(na, false);
  for (int i = 0; i < na; ++i) {
    const double stretch = (p - aerial[i]).norm() - robot.aerial_cable_lengths[i];
    ws.taut[i] = stretch > 0.0;
    ws.tensions[i] = kAerialCableStiffness * std::max(0.0, stretch);
  }
  for (int j = 0; j < robot.n_ground(); ++j) {
    const double len = (p - robot.ground_anchors[j]).norm();
    ws.winch_lengths.push_back(len);
    ws.tensions[na + j] = winch_tension(robot, len, 0.0, winch_commands[j], feedforward[j]);
  }
  return ws;
}

}  // namespace ctap
