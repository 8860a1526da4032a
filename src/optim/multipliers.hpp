// Multipliers for a primal point that did not come from a solve (a learned or sampled guess), so
// that Ipopt can start warm from it: least-squares multipliers of the constraints that are
// active at the point, the central path's mu / slack for the others.
#pragma once

#include <Eigen/Core>

#include "ctap/optim/nlp.hpp"
#include "ctap/optim/optimizer.hpp"

namespace ctap::optim {

struct MultiplierEstimate {
  Multipliers multipliers;  // Ipopt's convention: grad f + J^T y - z_lower + z_upper = 0
  int active = 0;           // constraint rows and bounds treated as active
  double residual = 0.0;    // max |grad f + J^T y - z_lower + z_upper| at the estimate
};

// At x (within the variable bounds): constraints and bounds with slack <= active_tol are active;
// their multipliers minimise the Lagrangian gradient over the variables not at a bound, with the
// sign of an active inequality enforced (a wrong sign makes it inactive; a few passes). Equality
// multipliers are free. Inactive ones are mu / slack, as on the central path at barrier mu.
MultiplierEstimate estimate_multipliers(const Nlp& nlp, const Eigen::VectorXd& x, double mu,
                                        double active_tol = 1e-3);

}  // namespace ctap::optim
