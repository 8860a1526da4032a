// Resolving the actuation redundancy of a guess before the solve. With the platform path fixed,
// a CTAP's UAVs can still move on their cable spheres and its tensions along the equilibrium's
// null space; a learned rollout resolves that freedom its own way, the optimizer another
// (benchmarks/README.md, "Warm starts"). This pass moves the UAVs and picks the tensions and T
// that minimise the transcription's own UAV-motion, tension-regularity and time cost with the
// platform path held, so that a warm start begins near the optimizer's choice.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "model/geometry.hpp"
#include "model/robot.hpp"
#include "optim/transcription.hpp"

namespace ctap::optim {

// The tensions that minimise the tension-regularity cost, mean ((t - mid) / half-range)^2, among
// those in equilibrium with the platform's weight and within the bounds: exact for four cables
// (a segment), otherwise the unconstrained minimiser when it is within the bounds and the
// statics' choice when not. `feasible` is false when no tensions within the bounds exist.
Eigen::VectorXd regular_tensions(const RobotParams& robot, const Vec3& platform,
                                 const std::vector<Vec3>& aerial, bool* feasible);

// The reduced problem at a transcription point x: UAV directions u_{i,k} on their cable spheres
// for knots 1..N (knot 0 is the fixed start) and the duration T, with the platform path of x
// held. Cost: the transcription's UAV-motion term, its tension regularity at regular_tensions,
// its time term, and a quadratic penalty on UAV steps beyond the speed limit at T.
class RedundancyProblem {
 public:
  RedundancyProblem(const Transcription& tr, const Eigen::VectorXd& x);

  struct State {
    std::vector<std::vector<Vec3>> u;  // [knot][uav], unit vectors
    double T = 0.0;
  };
  const State& start() const { return start_; }
  // Tangent coordinates: two per UAV and knot 1..N (a basis of the tangent plane at the state's
  // u), then T.
  int dimension() const { return 2 * n_aerial_ * N_ + 1; }
  double min_duration() const { return T_min_; }  // T's lower bound, the winch rates' need included
  State retract(const State& s, const Eigen::VectorXd& d) const;

  double cost(const State& s) const;
  // Gradient of cost() in tangent coordinates and its Gauss-Newton Hessian (sparse: knots couple
  // their neighbours and T).
  void linearize(const State& s, Eigen::VectorXd& gradient,
                 std::vector<Eigen::Triplet<double>>& hessian) const;
  // Knots whose UAV placement admits tensions within the bounds.
  std::vector<char> feasible_knots(const State& s) const;
  // Writes the state into x: UAV positions, regular tensions (the statics' choice or clamped
  // where none are feasible) and T (what the speed limits need at the new placements).
  void write(const State& s, Eigen::VectorXd& x) const;

 private:
  Vec3 aerial(const State& s, int k, int i) const;
  Eigen::VectorXd tension_residuals(int k, const std::vector<Vec3>& uk) const;
  void tangent_basis(const Vec3& u, Vec3& b1, Vec3& b2) const;
  int column(int k, int i) const { return 2 * (n_aerial_ * (k - 1) + i); }  // k >= 1

  const Transcription& tr_;
  RobotParams robot_;
  int N_, n_aerial_, m_;
  std::vector<Vec3> platform_;
  double motion_scale_;  // sqrt(weight * N) of the UAV-motion term
  Eigen::VectorXd tension_scale_, mid_;
  double time_weight_;
  double step_per_second_;  // UAV step per interval allowed per second of T
  double speed_penalty_ = 30.0;
  double T_min_, T_max_;  // T's bounds, the winch rates' need included
  State start_;
};

struct RedundancyResult {
  int iterations = 0;  // accepted Levenberg-Marquardt steps
  double cost_before = 0.0, cost_after = 0.0;
};

// Levenberg-Marquardt on RedundancyProblem from x's UAV placements; knots that admit feasible
// tensions keep admitting them. Overwrites x's UAVs, tensions and T (not its certificates).
RedundancyResult resolve_redundancy(const Transcription& tr, Eigen::VectorXd& x,
                                    int max_iterations = 30);

}  // namespace ctap::optim
