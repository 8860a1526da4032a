// Constraint blocks and costs of the CTAP transcription, one class per physical law.
#pragma once

#include <memory>
#include <vector>

#include "ctap/model/obstacle.hpp"
#include "ctap/model/robot.hpp"
#include "ctap/optim/layout.hpp"
#include "ctap/optim/nlp.hpp"

namespace ctap::optim {

// |a_i,k - p_k|^2 = L_i^2 at knots 1..N (knot 0 is fixed by the start).
std::unique_ptr<ConstraintBlock> make_closure(const Layout& lay, const RobotParams& robot);
// sum_c t_c u_c(p, a) = m g e_z at every knot: aerial u = (a - p) / L, ground u = (g - p)/|g - p|.
std::unique_ptr<ConstraintBlock> make_equilibrium(const Layout& lay, const RobotParams& robot);
// |a_i,k+1 - a_i,k|^2 <= (v_a T / N)^2.
std::unique_ptr<ConstraintBlock> make_uav_speed(const Layout& lay, double v_max);
// -v_l T / N <= |g_j - p_k+1| - |g_j - p_k| <= v_l T / N, as two rows.
std::unique_ptr<ConstraintBlock> make_winch_rate(const Layout& lay, const RobotParams& robot,
                                                 double v_max);
// |a_i,k - a_l,k|^2 >= d_min^2 at knots 1..N.
std::unique_ptr<ConstraintBlock> make_uav_separation(const Layout& lay, double d_min);
// Separating-plane certificates (OBCA): lambda >= 0 (bounds), |A^T lambda|^2 <= 1, and
// (A e - b)^T lambda >= margin for every point e of the swept body.
std::unique_ptr<ConstraintBlock> make_obstacle_avoidance(const std::vector<SweptBody>& bodies,
                                                         const std::vector<Obstacle>& obstacles);

struct CostWeights {
  double path = 1.0;      // N * sum |p_k+1 - p_k|^2: the path length at uniform speed [m^2]
  double aerial = 0.1;    // N * sum |a_k+1 - a_k|^2 over UAVs
  double tension = 0.01;  // mean over knots and cables of ((t - mid) / half-range)^2
  double time = 0.02;     // T [s]
};
std::unique_ptr<CostTerm> make_path_cost(const Layout& lay, double weight);
std::unique_ptr<CostTerm> make_aerial_cost(const Layout& lay, double weight);
std::unique_ptr<CostTerm> make_tension_cost(const Layout& lay, const RobotParams& robot,
                                            double weight);
std::unique_ptr<CostTerm> make_time_cost(const Layout& lay, double weight);

}  // namespace ctap::optim
