#pragma once
// The paper's 2-D centring experiment (paper: "Pipe Center Estimation and Tracking"): a point robot in
// a circle of radius r, one downward ray and one ray swept in 9 deg steps, U(-0.04, 0.04) m noise on
// each intersection coordinate, runs from uniform random starts in the disc, three sweeps each, the
// robot moved by the confidence-weighted controller as a kinematic point: p += plant_speed * u * dt.
// Runs the paper's estimator and ours on identical starts and noise draws. Pure and deterministic for a
// seed (own splitmix64 generator, not std distributions); allocates its result. Throws on bad options.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "pipescan/core/centre/centre_estimator.h"
#include "pipescan/core/centre/centring_controller.h"

namespace pipescan::core {

// Ours' controller in the experiment: the BlueROV2 defaults stiffened to full command at 10 cm and no
// D term (the kinematic plant has no inertia to damp); ours' estimate is accurate enough for it.
CentringControllerOptions ours_sim2d_controller_options();

struct Sim2dOptions {
  // r, m. The paper's text says "0.46 cm" (a slip): 0.23 m is its 46 cm pipe, 0.46 m the other reading.
  double radius_m = 0.23;
  int runs = 100;         // paper: 100. >= 1
  int sweeps = 3;         // paper: three full sweeps. >= 1
  double step_deg = 9.0;  // swept-ray increment (paper: 9 deg); 360 / step_deg steps per sweep. (0, 180]
  // Uniform noise U(-h, h) added to each coordinate of each intersection, m (paper: 0.04). >= 0.
  double noise_half_width_m = 0.04;
  std::uint64_t seed = 2026;
  // Starts are uniform over the disc of radius fraction * r ("a random location within the circle"). (0, 1].
  double start_radius_fraction = 1.0;
  // Clock angle of the first swept ray (0 = up, 90 = starboard: the Ping360 default zero), deg.
  double sweep_start_deg = 0.0;
  // Time per step: one Ping360 ping, 4.5 s per 40-step sweep (paper). > 0.
  double step_dt_s = 4.5 / 40.0;
  // Kinematic plant: speed at full command, m/s. 0.5 m/s is a cautious BlueROV2 sway/heave speed. > 0.
  double plant_speed_m_s = 0.5;
  // "Converged" = the robot comes within this of the centre (paper: 0.05 m). > 0.
  double converge_radius_m = 0.05;
  // Ours' lateral dead reckoning (there is no DVL): each step's true lateral motion times (1 + e),
  // e ~ U(-f, f). Depth comes from the (exact) pressure sensor. Set ours_lateral_odometry = false to
  // give ours depth only. [0, 1].
  bool ours_lateral_odometry = true;
  double odometry_noise_fraction = 0.2;
  CentreEstimatorOptions paper_estimator = paper_estimator_options(0.23);
  CentreEstimatorOptions ours_estimator = ours_estimator_options(0.23);
  CentringControllerOptions paper_controller;
  CentringControllerOptions ours_controller = ours_sim2d_controller_options();
  // Runs whose per-step traces are kept in the result (for the convergence figure). >= 0.
  int trace_runs = 3;
};

// The tuned defaults (docs/centre-estimation.md) with every radius set to radius_m.
Sim2dOptions default_sim2d_options(double radius_m = 0.23);

// Empty when valid; otherwise one "Sim2dOptions::field = value: rule" per broken rule (nested included).
std::vector<std::string> validate(const Sim2dOptions& options);

struct Sim2dTrace {
  std::vector<double> distance_m;            // robot to centre; [0] = start, [k] = after step k
  std::vector<double> estimate_error_m;      // |estimated - true centre| after step k ([0] = 0: none yet)
  std::vector<Eigen::Vector2d> robot_m;      // robot position in the pipe frame (centre at 0)
  std::vector<Eigen::Vector2d> variance_m2;  // (sigma_x^2, sigma_z^2) the controller used at step k
  int steps_to_converge = -1;                // first k with distance_m[k] < converge radius; -1 never
};

struct Sim2dEstimatorResult {
  std::string name;  // "paper" or "ours"
  int runs = 0;
  int runs_converged = 0;
  // Over converged runs: steps until the robot first comes within converge_radius_m (0 if it starts there).
  double mean_steps_to_converge = 0.0;
  double median_steps_to_converge = 0.0;
  int max_steps_to_converge = 0;
  // Mean over converged runs of each run's mean distance to the centre over the steps after convergence.
  double mean_steady_state_error_m = 0.0;
  double rms_steady_state_error_m = 0.0;  // root of the pooled mean square, same steps
  double mean_final_sweep_error_m = 0.0;  // mean distance over the last sweep, all runs
  int wall_contacts = 0;                  // steps at which the robot was stopped at the wall
  std::vector<double> mean_distance_m;    // per step, over all runs: the convergence figure
  std::vector<Sim2dTrace> traces;         // the first trace_runs runs
};

struct Sim2dVarianceSample {
  double theta_deg = 0.0;           // beam separation (beam_covariance.h)
  double paper_variance_m2 = 0.0;   // sigma^2(theta) of the paper's estimator options
  double ours_variance_x_m2 = 0.0;  // propagated, robot at the centre, swept point at theta
  double ours_variance_z_m2 = 0.0;
};

struct Sim2dResult {
  Sim2dOptions options;
  int steps_per_run = 0;
  Sim2dEstimatorResult paper;
  Sim2dEstimatorResult ours;
  std::vector<Sim2dVarianceSample> variance_curve;  // theta 0..359 deg, 1 deg apart (the variance figure)
};

// What `pipescan sim2d` calls. Throws std::invalid_argument when validate(options) is not empty.
Sim2dResult run_sim2d(const Sim2dOptions& options);

// One estimator/controller pair only (for parameter sweeps): runs, statistics and traces as above.
Sim2dEstimatorResult run_sim2d_variant(const Sim2dOptions& options, const CentreEstimatorOptions& estimator,
                                       const CentringControllerOptions& controller, const std::string& name);

}  // namespace pipescan::core
