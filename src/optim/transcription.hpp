// Building the NLP of docs/model.md section 3 from a scenario, warm starts, and reading plans back.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "ctap/model/scenario.hpp"
#include "ctap/model/trajectory.hpp"
#include "ctap/optim/blocks.hpp"
#include "ctap/optim/layout.hpp"
#include "ctap/optim/nlp.hpp"

namespace ctap::optim {

struct TranscriptionOptions {
  // Number of intervals N; 0 chooses it from the lower bound so that the platform moves about
  // `knot_spacing` metres per interval (front- and back-side targets alike).
  int intervals = 0;
  double knot_spacing = 0.06;  // [m]
  int min_intervals = 16, max_intervals = 60;
  double speed_margin = 0.85;  // plan at this fraction of the UAV speed and winch rate limits
  double max_time = 120.0;     // upper bound on T [s]
  // > 0: T fixed at this [s], and moving obstacles time-indexed: each interval kept clear of the
  // box its obstacle sweeps over that interval (the last one's until settle_time after T)
  double fixed_duration = 0.0;
  // [s] time-indexed, a moving obstacle is kept clear of over the intervals that begin before
  // this time only (a prediction's horizon: where it will be later is not known); static
  // obstacles over all
  double obstacle_horizon = INFINITY;
  double settle_time = 3.0;     // [s] (as execute_plan settles)
  double fixed_interval = 0.2;  // [s] per interval at a fixed duration (intervals = 0)
  // dual certificates of a guess: the largest-margin plane (true) or the best face's plane
  bool max_margin_certificates = true;
  CostWeights weights;
};

// N for a scenario: options.intervals, or when that is 0 at a fixed duration one interval per
// fixed_interval seconds, else from the path-length bound (knot_spacing metres per interval);
// within min_intervals and max_intervals.
int interval_count(const Scenario& scenario, const TranscriptionOptions& options);

class Transcription {
 public:
  // `certified`: the swept bodies (obstacle, interval, body) that get a certificate, by their
  // index in swept_bodies() of the transcription that certifies all (the default, empty); a body
  // left out is not kept clear of its obstacle (OptimizerOptions::certificate_screening).
  Transcription(const Scenario& scenario, const TranscriptionOptions& options,
                const std::vector<char>& certified = {});

  const Nlp& nlp() const { return nlp_; }
  const Scenario& scenario() const { return scenario_; }
  const TranscriptionOptions& options() const { return options_; }
  const Layout& layout() const { return layout_; }
  const std::vector<SweptBody>& swept_bodies() const { return bodies_; }
  // The obstacles' shapes as the swept bodies meet them (SweptBody::geometry): the scenario's,
  // or time-indexed the box of each obstacle over each interval.
  const std::vector<Obstacle>& geometries() const { return geometries_; }

  // A primal point from any trajectory: resampled at the knots (uniform in time), tensions from
  // the statics, T from the trajectory's duration (at least what the speed limits need), and the
  // dual certificates from the geometry (the face that best separates each swept body).
  Eigen::VectorXd initial_point(const Trajectory& guess) const;
  // The straight line from start to target with the UAVs carried along (the cold start).
  Trajectory straight_line_guess() const;
  // Dual certificates for the bodies at x (overwrites the dual part of x).
  void set_duals_from_geometry(Eigen::VectorXd& x) const;
  // Moves each body's certificate to the analytic centre of its feasible set at x's points (where
  // the barrier solution puts the certificates of a body that does not touch, whatever the
  // barrier parameter). Starts from x's certificate; a body whose certificate set has no strictly
  // feasible point near it keeps its certificate. Returns the number of bodies centred.
  int center_certificates(Eigen::VectorXd& x) const;

  // The plan at the knots as a Trajectory (times k T / N, winch lengths |g - p|).
  Trajectory trajectory(const Eigen::VectorXd& x) const;

 private:
  Scenario scenario_;
  TranscriptionOptions options_;
  Layout layout_;
  std::vector<Obstacle> geometries_;
  std::vector<SweptBody> bodies_;
  Nlp nlp_;
};

}  // namespace ctap::optim
