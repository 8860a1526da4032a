// Quasi-static equilibrium of the platform: tension distribution and forward statics.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "ctap/model/robot.hpp"

namespace ctap {

using Matrix3X = Eigen::Matrix<double, 3, Eigen::Dynamic>;

// Unit vectors from the platform to each cable's anchor (aerial first, then ground): W, 3 x m.
Matrix3X cable_directions(const RobotParams& robot, const Vec3& platform,
                          const std::vector<Vec3>& aerial);

struct TensionSolution {
  bool feasible = false;
  Eigen::VectorXd tensions;  // chosen distribution [N] (closest to mid-range), empty if infeasible
  double slack = 0.0;        // least distance of the chosen tensions to their bounds [N]
  // m = 4, rank 3: feasible tensions are t0 + lambda n, lambda in [lambda_lo, lambda_hi]
  bool closed_form = false;
  Eigen::VectorXd t0, null_vector;
  double lambda_lo = 0.0, lambda_hi = 0.0;
};

// Four cables with a rank-3 W: the tensions in equilibrium, W t = weight * e_z, are the line
// t0 + lambda n (n of unit length); those within [lo, hi] have lambda in [lambda_lo, lambda_hi]
// (an empty range: none). Fixed-size, no allocation. `valid` is false for a rank-deficient W.
struct TensionSegment {
  bool valid = false;
  Eigen::Vector4d t0 = Eigen::Vector4d::Zero(), n = Eigen::Vector4d::Zero();
  double lambda_lo = 0.0, lambda_hi = 0.0;
  bool feasible() const { return valid && lambda_lo <= lambda_hi; }
};
TensionSegment tension_segment(const Eigen::Matrix<double, 3, 4>& W, double weight,
                               const Eigen::Vector4d& lo, const Eigen::Vector4d& hi);

// Tensions t with W t = weight * e_z and lo <= t <= hi. For four cables with rank-3 W the
// feasible set is a segment found in closed form; otherwise the vertices of the feasible polytope
// are enumerated (exact, for the small m of a CTAP).
TensionSolution solve_tensions(const Matrix3X& W, double weight, const Eigen::VectorXd& lo,
                               const Eigen::VectorXd& hi);

// The same, with the robot's bounds and weight.
TensionSolution solve_tensions(const RobotParams& robot, const Vec3& platform,
                               const std::vector<Vec3>& aerial);

// The same within `fraction` of each cable's rating (a planning margin; at least tension_min).
TensionSolution solve_tensions_within(const RobotParams& robot, const Vec3& platform,
                                      const std::vector<Vec3>& aerial, double fraction);

// Every vertex of {t : W t = f, lo <= t <= hi} (the general path, also a reference in tests).
std::vector<Eigen::VectorXd> tension_polytope_vertices(const Matrix3X& W, const Vec3& f,
                                                       const Eigen::VectorXd& lo,
                                                       const Eigen::VectorXd& hi);

// The same for five or more cables that span space (else false), each vertex with the three
// cables free at it (the others at a bound) and the inverse of their directions: what the
// vertices' derivatives need (dt_free = -inverse (dW t) for a change dW of the directions).
struct TensionVertices {
  int m = 0;
  std::vector<double> t;                 // m values per vertex
  std::vector<std::array<int, 3>> free;  // per vertex
  std::vector<Eigen::Matrix3d> inverse;  // per vertex
  int count() const { return m > 0 ? static_cast<int>(t.size()) / m : 0; }
};
bool tension_vertices(const Matrix3X& W, const Vec3& f, const Eigen::VectorXd& lo,
                      const Eigen::VectorXd& hi, TensionVertices& out);

struct ForwardStatics {
  bool feasible = false;  // false when the cables cannot all reach one point
  Vec3 platform = Vec3::Zero();
  Eigen::VectorXd tensions;  // [N], 0 for slack cables
  std::vector<bool> taut;
};

// Where the platform settles for given UAV positions and winch lengths: the lowest point that every
// cable allows, argmin z s.t. |p - a_i| <= L_i, |p - g_j| <= l_j. Solved exactly by enumerating
// active sets of one, two and three spheres; the KKT multipliers are the tensions.
ForwardStatics forward_statics(const RobotParams& robot, const std::vector<Vec3>& aerial,
                               const std::vector<double>& winch_lengths);

// The winch law (docs/model.md section 6): a torque-limited, pretensioned motor. It pulls with
// clamp(t_ff + k_p (length - command) + k_d rate_error, tension_min, tension_max_ground), where
// rate_error is the cable's rate minus the commanded rate (damping of the tracking error, so
// that reeling at the commanded speed costs no tension): it tracks its
// commanded length while the tension stays in range, pays out rather than pull harder than its
// rating and reels in rather than let the cable go slack. The same law in the simulation, the
// quasi-static model and the training environment.
double winch_tension(const RobotParams& robot, double length, double rate_error, double command,
                     double feedforward);
// Where a winch's command goes when it gives way (anti-windup): at a tension bound the drum turns,
// so the command follows the cable to the length where the law's position part meets the bound.
// Inside the range the command is returned unchanged.
double winch_give_way(const RobotParams& robot, double length, double command, double feedforward);

// Each winch's feed-forward tension at a scenario's start: the start's tension distribution
// (tension_min where none is feasible), so that the platform rests where it starts.
std::vector<double> start_winch_feedforward(const RobotParams& robot, const Vec3& start,
                                            const std::vector<Vec3>& start_aerial);

struct WinchStatics {
  Vec3 platform = Vec3::Zero();
  Eigen::VectorXd tensions;           // [N], aerial first; 0 for a slack aerial cable
  std::vector<double> winch_lengths;  // the ground cables' lengths |g_j - p| [m]
  std::vector<bool> taut;             // aerial cables at their length (ground ones always are)
  double residual = 0.0;              // force balance left on the platform [N]
  int iterations = 0;
};

// [N/m] the stiffness the quasi-static model gives an aerial cable (1 um per newton): a cable of
// fixed length, as MuJoCo's tendon limit, but smooth enough for Newton's method
constexpr double kAerialCableStiffness = 1e6;

// The energy winch_statics minimises, at platform position p: its weight's potential, each winch
// law's integral over its cable's length, each taut aerial cable's stretch; with its gradient
// (minus the net force on the platform) and Hessian.
struct PlatformEnergy {
  double value = 0.0;
  Vec3 gradient = Vec3::Zero();
  Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();
};
PlatformEnergy platform_energy(const RobotParams& robot, const std::vector<Vec3>& aerial,
                               const std::vector<double>& winch_commands,
                               const std::vector<double>& feedforward, const Vec3& p);

// Forward statics with torque-limited winches: where the platform rests for given UAV positions,
// winch commands and feed-forward tensions (docs/model.md section 6, at rest: no damping term). The
// platform minimises its potential energy plus each winch law's (a convex function of p; aerial
// cables as stiff pull-only springs), solved by Newton's method with a line search from
// `guess`. Always has an answer: UAVs that pull their cables apart show as huge tensions.
WinchStatics winch_statics(const RobotParams& robot, const std::vector<Vec3>& aerial,
                           const std::vector<double>& winch_commands,
                           const std::vector<double>& feedforward, const Vec3& guess);

}  // namespace ctap
