#include "pipescan/core/centre/sim2d.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "pipescan/core/centre/mounting.h"
#include "pipescan/core/options_check.h"

namespace pipescan::core {

namespace {

using detail::add_error;

constexpr double kDegToRad = std::numbers::pi / 180.0;
// A robot driven into the wall is stopped this far inside it (a point robot cannot leave the pipe).
constexpr double kWallClearance_m = 1e-3;

// splitmix64 (same on every platform, unlike std::uniform_real_distribution).
struct Random {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double symmetric(double half_width) { return (2.0 * uniform() - 1.0) * half_width; }
};

// Where the ray from p along dir meets the circle |x| = r (p inside).
Eigen::Vector2d ray_hit(const Eigen::Vector2d& p, const Eigen::Vector2d& dir, double r) {
  const double pd = p.dot(dir);
  const double t = -pd + std::sqrt(std::max(pd * pd - p.squaredNorm() + r * r, 0.0));
  return p + t * dir;
}

int steps_per_run(const Sim2dOptions& o) {
  return o.sweeps * static_cast<int>(std::lround(360.0 / o.step_deg));
}

}  // namespace

CentringControllerOptions ours_sim2d_controller_options() {
  CentringControllerOptions o;
  o.kp_x_per_m = 10.0;
  o.kp_z_per_m = 10.0;
  o.kd_x_s_per_m = 0.0;
  o.kd_z_s_per_m = 0.0;
  return o;
}

Sim2dOptions default_sim2d_options(double radius_m) {
  Sim2dOptions o;
  o.radius_m = radius_m;
  o.paper_estimator = paper_estimator_options(radius_m);
  o.ours_estimator = ours_estimator_options(radius_m);
  return o;
}

std::vector<std::string> validate(const Sim2dOptions& o) {
  std::vector<std::string> errors;
  if (!(std::isfinite(o.radius_m) && o.radius_m > 0.0))
    add_error(errors, "Sim2dOptions", "radius_m", o.radius_m, "must be > 0");
  if (o.runs < 1) add_error(errors, "Sim2dOptions", "runs", o.runs, "must be >= 1");
  if (o.sweeps < 1) add_error(errors, "Sim2dOptions", "sweeps", o.sweeps, "must be >= 1");
  if (!(o.step_deg > 0.0 && o.step_deg <= 180.0))
    add_error(errors, "Sim2dOptions", "step_deg", o.step_deg, "must be in (0, 180]");
  if (!(std::isfinite(o.noise_half_width_m) && o.noise_half_width_m >= 0.0))
    add_error(errors, "Sim2dOptions", "noise_half_width_m", o.noise_half_width_m, "must be >= 0");
  if (!(o.start_radius_fraction > 0.0 && o.start_radius_fraction <= 1.0))
    add_error(errors, "Sim2dOptions", "start_radius_fraction", o.start_radius_fraction, "must be in (0, 1]");
  if (!std::isfinite(o.sweep_start_deg))
    add_error(errors, "Sim2dOptions", "sweep_start_deg", o.sweep_start_deg, "must be finite");
  if (!(std::isfinite(o.step_dt_s) && o.step_dt_s > 0.0))
    add_error(errors, "Sim2dOptions", "step_dt_s", o.step_dt_s, "must be > 0");
  if (!(std::isfinite(o.plant_speed_m_s) && o.plant_speed_m_s > 0.0))
    add_error(errors, "Sim2dOptions", "plant_speed_m_s", o.plant_speed_m_s, "must be > 0");
  if (!(std::isfinite(o.converge_radius_m) && o.converge_radius_m > 0.0))
    add_error(errors, "Sim2dOptions", "converge_radius_m", o.converge_radius_m, "must be > 0");
  if (!(o.odometry_noise_fraction >= 0.0 && o.odometry_noise_fraction <= 1.0))
    add_error(errors, "Sim2dOptions", "odometry_noise_fraction", o.odometry_noise_fraction,
              "must be in [0, 1]");
  if (o.trace_runs < 0) add_error(errors, "Sim2dOptions", "trace_runs", o.trace_runs, "must be >= 0");
  for (const auto* est : {&o.paper_estimator, &o.ours_estimator}) {
    const char* name = est == &o.paper_estimator ? "paper_estimator" : "ours_estimator";
    for (const auto& e : validate(*est)) errors.push_back(std::string("Sim2dOptions::") + name + ": " + e);
    if (std::abs(est->two_point.radius_m - o.radius_m) > 1e-12)
      add_error(errors, "Sim2dOptions", name, est->two_point.radius_m,
                "two_point.radius_m must equal radius_m");
  }
  for (const auto* ctl : {&o.paper_controller, &o.ours_controller}) {
    const char* name = ctl == &o.paper_controller ? "paper_controller" : "ours_controller";
    for (const auto& e : validate(*ctl)) errors.push_back(std::string("Sim2dOptions::") + name + ": " + e);
  }
  return errors;
}

Sim2dEstimatorResult run_sim2d_variant(const Sim2dOptions& o, const CentreEstimatorOptions& estimator_options,
                                       const CentringControllerOptions& controller_options,
                                       const std::string& name) {
  Sim2dEstimatorResult result;
  result.name = name;
  result.runs = o.runs;
  const int steps = steps_per_run(o);
  const double r = o.radius_m;
  const int steps_per_sweep = static_cast<int>(std::lround(360.0 / o.step_deg));
  result.mean_distance_m.assign(static_cast<std::size_t>(steps) + 1, 0.0);

  CentreEstimator estimator(estimator_options);
  CentringController controller(controller_options);
  std::vector<int> converge_steps;
  double steady_sum = 0.0;
  double steady_sq_sum = 0.0;
  std::size_t steady_count = 0;
  double final_sum = 0.0;

  for (int run = 0; run < o.runs; ++run) {
    // Three streams per run, shared by both variants: the start, the sensor noise, the odometry error.
    const auto run_seed = o.seed + 0x632be59bd9b4e019ULL * static_cast<std::uint64_t>(run + 1);
    Random start_rng{run_seed};
    Random noise_rng{run_seed ^ 0xa0761d6478bd642fULL};
    Random odo_rng{run_seed ^ 0xe7037ed1a0b428dbULL};
    const double rho = o.start_radius_fraction * r * std::sqrt(start_rng.uniform());
    const double phi = 2.0 * std::numbers::pi * start_rng.uniform();
    Eigen::Vector2d robot(rho * std::cos(phi), rho * std::sin(phi));
    Eigen::Vector2d dead_reckoned(0.0, robot.y());

    estimator.reset();
    controller.reset();
    Sim2dTrace trace;
    const bool keep = run < o.trace_runs;
    auto record = [&](double distance, double estimate_error, const Eigen::Vector2d& variance) {
      if (!keep) return;
      trace.distance_m.push_back(distance);
      trace.estimate_error_m.push_back(estimate_error);
      trace.robot_m.push_back(robot);
      trace.variance_m2.push_back(variance);
    };
    record(robot.norm(), 0.0, Eigen::Vector2d::Constant(1.0));
    result.mean_distance_m[0] += robot.norm();
    int converged_at = robot.norm() < o.converge_radius_m ? 0 : -1;
    std::vector<double> distances(static_cast<std::size_t>(steps) + 1, 0.0);
    distances[0] = robot.norm();

    for (int k = 1; k <= steps; ++k) {
      const double clock = (o.sweep_start_deg + (k - 1) * o.step_deg) * kDegToRad;
      const Eigen::Vector2d down_hit = ray_hit(robot, Eigen::Vector2d(0.0, -1.0), r);
      const Eigen::Vector2d sweep_hit = ray_hit(robot, clock_direction(clock), r);
      const double h = o.noise_half_width_m;
      const Eigen::Vector2d down_noise(noise_rng.symmetric(h), noise_rng.symmetric(h));
      const Eigen::Vector2d sweep_noise(noise_rng.symmetric(h), noise_rng.symmetric(h));

      CentreEstimatorInput input;
      input.down_wall_body_m = down_hit - robot + down_noise;
      input.sweep_wall_body_m = sweep_hit - robot + sweep_noise;
      input.pose =
          SectionPose{o.ours_lateral_odometry ? dead_reckoned : Eigen::Vector2d(0.0, robot.y()), 0.0};
      const CentreEstimatorOutput est = estimator.update(input, o.step_dt_s);

      CentringInput ctl_in;
      ctl_in.centre_valid = est.estimate.initialised;
      ctl_in.centre_body_m = est.estimate.centre_body_m;
      ctl_in.centre_variance_m2 = est.control_variance_m2;
      ctl_in.height_m = robot.y();
      const CentringCommand cmd = controller.update(ctl_in, o.step_dt_s);

      const Eigen::Vector2d step_m = o.plant_speed_m_s * o.step_dt_s * Eigen::Vector2d(cmd.sway, cmd.heave);
      const Eigen::Vector2d before = robot;
      robot += step_m;
      if (robot.norm() > r - kWallClearance_m) {
        robot *= (r - kWallClearance_m) / robot.norm();
        ++result.wall_contacts;
      }
      const Eigen::Vector2d moved = robot - before;
      dead_reckoned.x() += moved.x() * (1.0 + odo_rng.symmetric(o.odometry_noise_fraction));
      dead_reckoned.y() = robot.y();

      const double distance = robot.norm();
      distances[static_cast<std::size_t>(k)] = distance;
      result.mean_distance_m[static_cast<std::size_t>(k)] += distance;
      // The estimate is of the centre relative to the robot *before* it moved; compare it there.
      const double estimate_error =
          est.estimate.initialised ? (est.estimate.centre_body_m - (-before)).norm() : 0.0;
      record(distance, estimate_error, est.control_variance_m2);
      if (converged_at < 0 && distance < o.converge_radius_m) converged_at = k;
    }

    if (converged_at >= 0) {
      converge_steps.push_back(converged_at);
      double sum = 0.0;
      int count = 0;
      for (int k = converged_at + 1; k <= steps; ++k) {
        const double d = distances[static_cast<std::size_t>(k)];
        sum += d;
        steady_sq_sum += d * d;
        ++count;
        ++steady_count;
      }
      if (count > 0) steady_sum += sum / count;
    }
    double final_run = 0.0;
    for (int k = steps - steps_per_sweep + 1; k <= steps; ++k)
      final_run += distances[static_cast<std::size_t>(k)];
    final_sum += final_run / steps_per_sweep;
    trace.steps_to_converge = converged_at;
    if (keep) result.traces.push_back(std::move(trace));
  }

  for (double& d : result.mean_distance_m) d /= o.runs;
  result.runs_converged = static_cast<int>(converge_steps.size());
  result.mean_final_sweep_error_m = final_sum / o.runs;
  if (!converge_steps.empty()) {
    double sum = 0.0;
    for (int s : converge_steps) sum += s;
    result.mean_steps_to_converge = sum / static_cast<double>(converge_steps.size());
    std::sort(converge_steps.begin(), converge_steps.end());
    const std::size_t n = converge_steps.size();
    result.median_steps_to_converge =
        n % 2 == 1 ? converge_steps[n / 2] : 0.5 * (converge_steps[n / 2 - 1] + converge_steps[n / 2]);
    result.max_steps_to_converge = converge_steps.back();
    result.mean_steady_state_error_m = steady_sum / static_cast<double>(n);
    result.rms_steady_state_error_m =
        steady_count > 0 ? std::sqrt(steady_sq_sum / static_cast<double>(steady_count)) : 0.0;
  }
  return result;
}

Sim2dResult run_sim2d(const Sim2dOptions& options) {
  const auto errors = validate(options);
  detail::throw_if_invalid(errors);
  Sim2dResult result;
  result.options = options;
  result.steps_per_run = steps_per_run(options);
  result.paper = run_sim2d_variant(options, options.paper_estimator, options.paper_controller, "paper");
  result.ours = run_sim2d_variant(options, options.ours_estimator, options.ours_controller, "ours");

  // The variance figure: robot at the centre, Ping1D point straight down, swept point at theta.
  const double r = options.radius_m;
  const Eigen::Vector2d down(0.0, -r);
  for (int deg = 0; deg < 360; ++deg) {
    Sim2dVarianceSample s;
    s.theta_deg = deg;
    const double theta = deg * kDegToRad;
    s.paper_variance_m2 = paper_variance_m2(theta, options.paper_estimator.covariance);
    const Eigen::Vector2d sweep = r * clock_direction(std::numbers::pi + theta);
    const TwoPointCentre tp = solve_two_point_centre(down, sweep, options.ours_estimator.two_point);
    const Eigen::Matrix2d cov = two_point_covariance(tp, down, sweep, r, options.ours_estimator.covariance);
    s.ours_variance_x_m2 = cov(0, 0);
    s.ours_variance_z_m2 = cov(1, 1);
    result.variance_curve.push_back(s);
  }
  return result;
}

}  // namespace pipescan::core
