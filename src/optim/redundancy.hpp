// Resolving the actuation redundancy of a guess before the solve. Along a platform path a
// CTAP's UAVs can still move on their cable spheres and its tensions along the equilibrium's
// null space; a learned rollout resolves that freedom its own way, the optimizer another. This
// pass re-chooses the UAV placements, tensions and T
// (and, by default, nudges the platform path) to minimise the transcription's own cost, with its
// constraints as penalties, so that a warm start with estimated multipliers begins near the
// optimizer's choice. A cheap Gauss-Newton pass, not a solve: Ipopt makes the result exact.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "ctap/model/geometry.hpp"
#include "ctap/model/robot.hpp"
#include "ctap/model/statics.hpp"
#include "ctap/optim/knot_banded_matrix.hpp"
#include "ctap/optim/transcription.hpp"

namespace ctap::optim {

// The tensions that minimise the tension-regularity cost, mean ((t - mid) / half-range)^2 (mid and
// half-range of each rating, as the transcription's cost), among those in equilibrium with the
// platform's weight and within the bounds [tension_min, planning_tension_max] (the transcription's
// variable bounds, not the ratings: what is written must satisfy them): exact for four cables
// (a segment), otherwise the unconstrained minimiser when it is within the bounds and the
// statics' choice when not. `feasible` is false when no tensions within the bounds exist; then
// the tensions returned are in equilibrium but out of bounds: for four cables those of least
// squared bound violation (continuous with the feasible case), else the unconstrained minimiser.
Eigen::VectorXd regular_tensions(const RobotParams& robot, const Vec3& platform,
                                 const std::vector<Vec3>& aerial, bool* feasible);

struct RedundancyOptions {
  // Also move the platform path (knots 1..N-1, its path-length term and winch-rate limits join
  // the cost); false: only the UAVs and T move.
  bool move_platform = true;
  // The separating planes are re-derived from the moved bodies this many times (rounds of at most
  // max_iterations steps each): a fixed plane lets a body slide along an obstacle's face but not
  // round its edge.
  int plane_rounds = 3;
  int max_iterations = 10;  // steps per round
  // Penalise UAV pairs nearer than the transcription's separation (a wall that keeps UAVs from
  // passing each other; resolve_redundancy turns it on for a second pass where the first ran two
  // UAVs together).
  bool separation = false;
};

// The reduced problem at a transcription point x: UAV directions u_{i,k} on their cable spheres
// for knots 1..N (knot 0 is the fixed start), optionally the platform positions of knots 1..N-1,
// and the duration T. Cost: the transcription's UAV-motion, tension-regularity (at
// regular_tensions) and time terms, with a moving platform its path term; quadratic penalties on
// UAV steps beyond the speed limit at T, on winch steps beyond theirs (moving platform), on
// tensions out of bounds where none are feasible, optionally on UAVs nearer each other than the
// transcription's separation, and on points on the wrong side of the separating planes that x's
// certificates define (held fixed within the problem, re-derived by resolve_redundancy between
// rounds: a smooth stand-in for obstacle avoidance that the solve then makes exact).
class RedundancyProblem {
 public:
  RedundancyProblem(const Transcription& tr, const Eigen::VectorXd& x,
                    const RedundancyOptions& options = {});

  struct State {
    std::vector<Vec3> p;               // [knot]
    std::vector<std::vector<Vec3>> u;  // [knot][uav], unit vectors
    double T = 0.0;
  };
  const State& start() const { return start_; }
  // Tangent coordinates: per knot 1..N, three for the platform (when it moves, knots < N) and two
  // per UAV (a basis of the tangent plane at the state's u); then T.
  int dimension() const { return dimension_; }
  double min_duration() const { return T_min_; }  // T's lower bound
  State retract(const State& s, const Eigen::VectorXd& d) const;

  double cost(const State& s) const;
  // Gradient of cost() in tangent coordinates and its Gauss-Newton Hessian (knots couple their
  // neighbours and T), into a matrix of hessian_shape().
  void linearize(const State& s, Eigen::VectorXd& gradient, KnotBandedMatrix& hessian) const;
  KnotBandedMatrix hessian_shape() const;
  // Writes the state into x: positions, regular tensions (clamped where none are feasible) and T
  // (what the speed limits need at the new positions). Not the certificates.
  void write(const State& s, Eigen::VectorXd& x) const;

 private:
  // Residuals with their Jacobians in tangent coordinates, in flat arrays reused between
  // evaluations: block b has residuals r[row0, row0 + rows) and columns cols[col0, col0 + ncols),
  // column c's values at J[j0 + c * rows].
  struct Residuals {
    struct Block {
      int row0, rows, col0, ncols, j0;
    };
    // the arrays keep their size between evaluations (no refill); rows, values and ncols say how
    // much of r, J and cols is in use
    std::vector<double> r, J;
    std::vector<int> cols;
    std::vector<Block> blocks;
    int rows = 0, values = 0, ncols = 0;
    double linear = 0.0;  // the time term, w T
    void clear() {
      rows = values = ncols = 0;
      blocks.clear();
    }
    double* begin(int rows);  // a new block of `rows` residuals, to fill
    double* column(int col);  // a column of the newest block, to fill
  };
  void evaluate(const State& s, Residuals& out, bool jacobians) const;
  Vec3 aerial(const State& s, int k, int i) const;
  // the 2m tension residuals of a knot's platform p and UAV directions u[0, n_aerial), into r
  void tension_residuals(const Vec3& p, const Vec3* u, double* r) const;
  // knot k's regularity residuals (those of the bounds are zero here) with their Jacobian columns
  // in closed form, appended to out; false (nothing appended) where there is no closed form: two
  // cables, no feasible tensions, or four cables other than one at its bound not spanning space
  bool analytic_tensions(const State& s, int k, const std::vector<std::array<Vec3, 2>>& basis,
                         Residuals& out) const;
  // the same for five or more cables: their weighted minimiser within its bounds, else the
  // centroid of the tension polytope's vertices (each differentiated with its active set)
  bool analytic_tensions_many(const State& s, int k, const std::vector<std::array<Vec3, 2>>& basis,
                              Residuals& out) const;
  // the same for three cables, whose only tensions W^-1 f are feasible (else false)
  bool analytic_tensions3(const State& s, int k, const std::vector<std::array<Vec3, 2>>& basis,
                          Residuals& out) const;
  // column(col, dW) for each of knot k's tangent coordinates, dW the change it makes of the unit
  // cable directions W (3 x m): the ground cables' when the platform moves, a UAV's
  // own when its direction does
  template <class Directions, class Column>
  void direction_columns(const State& s, int k, const std::vector<std::array<Vec3, 2>>& basis,
                         const Directions& W, Column&& column) const;
  void tangent_basis(const Vec3& u, Vec3& b1, Vec3& b2) const;
  bool platform_moves(int k) const { return options_.move_platform && k >= 1 && k < N_; }
  int p_column(int k) const { return offset_[k]; }  // platform_moves(k)
  int u_column(int k, int i) const { return offset_[k] + (platform_moves(k) ? 3 : 0) + 2 * i; }

  const Transcription& tr_;
  RedundancyOptions options_;
  const RobotParams& robot_;  // tr_'s
  int N_, n_aerial_, m_;
  std::vector<int> offset_;  // first tangent coordinate of knot k (k >= 1)
  int dimension_ = 0;
  std::vector<Eigen::RowVector3d> plane_normal_;  // per swept body, from x's certificates
  std::vector<double> plane_offset_;
  mutable Residuals scratch_;
  mutable TensionVertices vertices_scratch_;                // analytic_tensions_many's
  mutable std::vector<Vec3> aerial_scratch_, u_scratch_;    // tension_residuals', evaluate's
  mutable std::vector<std::array<Vec3, 2>> basis_scratch_;  // evaluate's tangent bases
  double path_scale_, motion_scale_;  // sqrt(weight * N) of the path and UAV-motion terms
  Eigen::VectorXd tension_scale_, mid_;
  double time_weight_;
  double uav_step_per_second_, winch_step_per_second_;  // per interval, per second of T
  // [1/m], [1/N]. The tensions' is soft: at the optimum a cable or two sit at a bound, where a
  // Gauss-Newton step (whose model has no row for a bound its tension is inside) runs them a
  // little out; a stiff penalty rejects those steps, and the solve settles the bounds anyway.
  double speed_penalty_ = 30.0, plane_penalty_ = 100.0, tension_penalty_ = 3.0;
  double separation_penalty_ = plane_penalty_;  // [1/m]: as the planes', both keep bodies apart
  double T_min_, T_max_;
  State start_;
};

struct RedundancyResult {
  int iterations = 0;        // accepted Levenberg-Marquardt steps, all rounds
  double cost_before = 0.0;  // the first round's cost at x
  double cost_after = 0.0;   // the last round's at the result
};

// Levenberg-Marquardt on RedundancyProblem from x, in options.plane_rounds rounds; where that
// brings two UAVs of a knot nearer than half the transcription's separation, again from x with
// options.separation. Overwrites x's positions, tensions and T (within the variable bounds) and
// its certificates: between rounds re-derived from the geometry except for bodies inside their
// obstacle (they keep their plane), at the end all of them, as
// Transcription::set_duals_from_geometry does.
RedundancyResult resolve_redundancy(const Transcription& tr, Eigen::VectorXd& x,
                                    const RedundancyOptions& options = {});

// The distance between the nearest two UAVs of any knot after the start at x [m] (infinite with
// one UAV).
double nearest_uavs(const Transcription& tr, const Eigen::VectorXd& x);

}  // namespace ctap::optim
