// Where each knot's variables live in the NLP vector.
#pragma once

#include <vector>

#include "ctap/model/geometry.hpp"

namespace ctap::optim {

// Per knot k = 0..N: platform p (3), UAVs a_i (3 each), tensions t_c (one per cable, aerial first).
// Then the total time T. Then the dual certificates (one lambda vector per swept body).
struct Layout {
  int intervals = 0;  // N
  int n_aerial = 0, n_ground = 0;
  int stride() const { return 3 + 3 * n_aerial + n_aerial + n_ground; }
  int knots() const { return intervals + 1; }
  int p(int k) const { return k * stride(); }
  int a(int i, int k) const { return k * stride() + 3 + 3 * i; }
  int t(int c, int k) const { return k * stride() + 3 + 3 * n_aerial + c; }
  int time() const { return knots() * stride(); }
  int duals_begin() const { return time() + 1; }
};

// A point of a swept body: a variable triple, or a constant (a ground anchor).
struct PointRef {
  int var = -1;
  Vec3 constant = Vec3::Zero();
  Vec3 eval(const double* x) const {
    return var < 0 ? constant : Vec3(x[var], x[var + 1], x[var + 2]);
  }
};

// One body (platform, UAV, or cable) over one interval [k, k+1] against one obstacle: every point
// listed (the body's ends at both knots) must be on the far side of one separating plane.
struct SweptBody {
  int obstacle = 0;  // in the scenario
  int geometry = 0;  // in Transcription::geometries(): where the obstacle is over the interval
  int interval = 0;
  int kind = 0;         // 0 platform, 1 uav, 2 aerial cable, 3 ground cable
  int index = 0;        // which UAV or cable
  double margin = 0.0;  // required distance [m]
  std::vector<PointRef> points;
  int dual = 0;  // first variable of lambda
};

}  // namespace ctap::optim
