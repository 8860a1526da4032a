// Obstacle screening for scenes with many obstacles: the optimizer's NLP carries the certificates
// of only the obstacles near the path (constraint generation), so that its size follows the
// clutter along the path instead of the whole scene.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ctap/model/scenario.hpp"
#include "ctap/optim/optimizer.hpp"
#include "ctap/optim/transcription.hpp"

namespace ctap::optim {

struct ScreeningOptions {
  // scenes with at most this many obstacles are solved whole (the paper's and the real-world
  // case among them)
  int solve_whole_up_to = 8;
  // [m] an obstacle enters the NLP when some body, with its planning radius, comes this near it
  // along the guess, or along a solution (its points and between them, about 5 cm apart)
  double near = 0.25, margin = 0.05;
  int max_rounds = 6;  // solves in all; the last one's result stands
};

// The obstacles (indices) that some body along `path` comes within `distance` of, planning radii.
std::vector<int> obstacles_near(const Scenario& scenario, const Trajectory& path, double distance,
                                const std::vector<int>& among);

// The swept bodies of `whole` (a transcription certifying every body) whose clearance from their
// obstacle at x's points, beyond their margin, is below `distance`: a mask of the bodies to
// certify, for Transcription's constructor. Bodies against obstacles other than boxes always.
// Reads x's positions alone: a point of any transcription of the same scenario and options.
std::vector<char> bodies_near(const Transcription& whole, const Eigen::VectorXd& x,
                              double distance);

// optimize() with screening: on a scene of more than `solve_whole_up_to` obstacles, solved first
// with the obstacles near the guess (the straight line when none), then re-solved from each
// solution with every obstacle it comes within `margin` of added, until none is (or the rounds
// or the deadline run out: a plan that still comes near an unscreened obstacle is then reported
// as not ok, kFailed). The intervals are those of the whole scene. Iterations and Ipopt's times
// add up, solve_time_s is the whole call's;
// `initial_guess` says how many obstacles the NLP held. Smaller scenes: optimize() itself.
OptimizerResult optimize_screened(const Scenario& scenario, const OptimizerOptions& options,
                                  const std::optional<Trajectory>& guess,
                                  const std::string& guess_name,
                                  const ScreeningOptions& screening = {});

}  // namespace ctap::optim
