#pragma once
// Robust circle fit over recent wall points (ours; the paper uses two). In: wall points in the body
// cross-section frame (m; x starboard, z up) with the robot's level-frame pose at capture (depth change,
// lateral dead reckoning, roll; pitch/yaw ignored) and time. Out: centre in the current body frame,
// radius, covariance (mirror ambiguity included), status. MSAC (2-point samples with known r, 3 without)
// -> Taubin -> Gauss-Newton on the geometric distance (fixed r when known), optionally with a constant
// relative drift of the centre over the window (ours on logs: no lateral odometry). Ping1D points may
// join (point-level fusion). Fixed-capacity ring, no allocation after construction, not thread-safe.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pipescan/core/angular_gap.h"

namespace pipescan::core {

// The robot's pose when a point was captured, in a level cross-section frame fixed to the pipe's
// section (x lateral, z up, m): position from the caller's depth change (z = -depth) and any lateral
// dead reckoning; roll (rad, positive = starboard down) from the IMU. Only differences matter.
struct SectionPose {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  double roll_rad = 0.0;
};

// A body-frame vector at `pose` -> level frame, and back (roll about the forward axis).
Eigen::Vector2d body_to_level(const Eigen::Vector2d& body_m, double roll_rad);
Eigen::Vector2d level_to_body(const Eigen::Vector2d& level_m, double roll_rad);

struct SweepCircleFitOptions {
  static constexpr std::size_t kMaxPoints = 128;
  // Known pipe radius, m; nullopt fits the radius too (slower, needs a wider arc). > 0.
  std::optional<double> radius_m = 0.23;
  // Newest points used per fit. 80 = one full Ping360 sweep at 9 deg (40 pings) plus as many Ping1D
  // returns. Longer windows average more noise but carry more motion-compensation error. 3..kMaxPoints.
  std::size_t window_points = 80;
  // Fewest inliers for a fit; 3 gives a centre from two sweep points and a Ping1D point. >= 3.
  std::size_t min_inliers = 3;
  // A point is an inlier when | ||q - c|| - r | is below this, m. The paper's simulated noise
  // (U(+-0.04) per coordinate) moves a point radially by up to 0.057 m; 0.06 keeps all honest points.
  // Lower rejects more multipath and more good points. > 0.
  double inlier_threshold_m = 0.06;
  // Random minimal samples drawn by MSAC; below this many possible pairs (or triples) all are tried.
  // More find the consensus more surely with many outliers (30 % outliers: 32 is ample). >= 1.
  int consensus_iterations = 48;
  // Gauss-Newton iterations on the geometric distance; it stops earlier on a step below 1e-5 m. >= 1.
  int refine_iterations = 8;
  // The fit must put the robot inside the circle with this margin, m (the paper's inside test):
  // rejects the mirror solution of a short arc. Negative allows the robot just outside (noise).
  double inside_margin_m = -0.02;
  // Fewer than this arc (deg) covered by the inliers around the centre: status SmallArc (centre kept but
  // its covariance says how little the arc constrains it). (0, 360].
  double min_arc_deg = 30.0;
  // Lower bound on the per-point residual sd used in the covariance, m (few points can fit "too well"). >= 0.
  double residual_sigma_floor_m = 0.01;
  // Seed of the sample generator; the fit is a pure function of the buffer and the seed.
  std::uint64_t seed = 0x5eed;
  // Points older than this (s, by the times given to add() and fit()) leave the window; nullopt keeps
  // window_points whatever their age (sim2d, where time is steps). > 0.
  std::optional<double> max_age_s;
  // Fit a constant velocity of the centre relative to the pose frame over the window as well: the
  // centre at a point's time is c + v (t - now). What pose differences do not explain (no lateral
  // odometry on logs, a bend moving the axis, a depth sensor lag) would otherwise lag the fit by half
  // the window. Costs noise; the prior below keeps short arcs well posed.
  bool estimate_drift = false;
  // Prior sd of that drift, m/s: BlueROV2 sway and the axis of a bend at 0.3 m/s forward speed stay
  // well below 0.1 m/s. Lower trusts the pose more. > 0.
  double drift_prior_sd_m_s = 0.1;
  // The same for the vertical drift. With depth in the pose only the pipe's own slope is left (0.5 %
  // at 0.3 m/s: 1.5 mm/s), so track sets 0.01 when telemetry is given; without depth the vertical
  // wander of the vehicle is drift too (0.1). > 0.
  double vertical_drift_prior_sd_m_s = 0.1;
  // Warm start: consecutive fits share all but a point or two of their window, so the last fit
  // (carried by its drift) is the first consensus hypothesis. When at least this fraction of the
  // window's points are its inliers, warm_start_consensus_iterations random samples replace
  // consensus_iterations (they can still beat it); the algebraic fit and the refinements run as in a
  // cold fit, so a consistent window reaches the same optimum. > 1 never starts warm. > 0.
  double warm_start_inlier_fraction = 0.9;
  int warm_start_consensus_iterations = 8;  // >= 0
};

// The fields as config keys (docs/formats.md): v(key, field) for each, v.table(name, nested) for a
// nested table, v.derived(key, field) for one set from the inputs, not from a config.
template <class V>
void visit_fields(V& v, SweepCircleFitOptions& o) {
  v.derived("radius_m", o.radius_m);  // the pipe's
  v("window_points", o.window_points);
  v("max_age_s", o.max_age_s);
  v("estimate_drift", o.estimate_drift);
  v("drift_prior_sd_m_s", o.drift_prior_sd_m_s);
  v("vertical_drift_prior_sd_m_s", o.vertical_drift_prior_sd_m_s);
  v("warm_start_inlier_fraction", o.warm_start_inlier_fraction);
  v("warm_start_consensus_iterations", o.warm_start_consensus_iterations);
  v("inlier_threshold_m", o.inlier_threshold_m);
}

// Empty when valid; otherwise one "SweepCircleFitOptions::field = value: rule" per broken rule.
std::vector<std::string> validate(const SweepCircleFitOptions& options);

enum class CircleFitStatus {
  Ok,
  TooFewPoints,  // fewer than min_inliers points, or inliers, in the window
  SmallArc,      // fitted, but the inliers span less than min_arc_deg
  Degenerate,    // no sample gave a circle containing the robot (colinear points, all outliers)
};

std::string_view to_string(CircleFitStatus status);

struct CircleFit {
  CircleFitStatus status = CircleFitStatus::TooFewPoints;
  Eigen::Vector2d centre_body_m = Eigen::Vector2d::Zero();      // in the body frame at `now`
  double radius_m = 0.0;                                        // the known radius, or the fitted one
  Eigen::Matrix2d covariance_m2 = Eigen::Matrix2d::Identity();  // of centre_body_m
  std::size_t points = 0;                                       // points in the window
  std::size_t inliers = 0;  // points within inlier_threshold_m of the final circle
  double rms_m = 0.0;       // of the inliers' geometric residuals
  double arc_deg = 0.0;     // angular span of the inliers seen from the centre
  // Distance of the wall all around from the centre, m: the median over 45-degree sectors of each
  // sector's median distance of the window's (motion-corrected) points, so the Ping1D's cluster below
  // counts once. With the radius fixed it says whether the points agree with it (a wrong radius, a
  // collapsed pipe). When the fixed-radius fit fails on a full window, taken about a free algebraic fit.
  // 0 when unknown (fewer than 4 sectors hold points).
  double median_distance_m = 0.0;
  Eigen::Vector2d drift_m_s = Eigen::Vector2d::Zero();  // estimate_drift: centre velocity (body frame)
  // Probability that the mirror image of the centre across the inliers' principal line is the true
  // one (short arcs cannot tell the two apart; the inside test only can when the robot is off the
  // chord): exp(-RSS/2 sigma^2) likelihoods of both. covariance_m2 includes (this) * d d^T, d the
  // distance between the two, so an ambiguous fit is not trusted. 0 = unambiguous.
  double mirror_probability = 0.0;
  int iterations = 0;  // Gauss-Newton iterations done

  bool usable() const { return status == CircleFitStatus::Ok; }
};

// Everything the fitter remembers (a plain value, no heap): state() and restore() for playback seeks.
struct SweepCircleFitState {
  struct Sample {
    Eigen::Vector2d level_m = Eigen::Vector2d::Zero();  // wall point in the level frame
    double t_s = 0.0;                                   // capture time (add()'s t_s)
  };
  std::array<Sample, SweepCircleFitOptions::kMaxPoints> ring{};
  std::size_t head = 0;   // next slot to write
  std::size_t count = 0;  // valid samples (<= kMaxPoints)
  std::uint64_t added = 0;
  // The last successful fit, level frame (warm_start_inlier_fraction); cleared by a failed fit.
  struct LastFit {
    Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
    Eigen::Vector2d drift_m_s = Eigen::Vector2d::Zero();
    double radius_m = 0.0;
    double t_s = 0.0;
  };
  std::optional<LastFit> last_fit;
};

namespace detail {
struct SweepCircle;  // a hypothesis: centre (level frame, m) and radius
}  // namespace detail

class SweepCircleFitter {
 public:
  // Throws std::invalid_argument when validate(options) is not empty.
  explicit SweepCircleFitter(const SweepCircleFitOptions& options = {});

  void reset();
  // Store a wall point measured in the body frame at `pose` at t_s. Non-finite points are ignored (false).
  bool add(const Eigen::Vector2d& wall_body_m, const SectionPose& pose, double t_s = 0.0);
  // Fit over the newest window_points samples (no older than max_age_s before now_s); the centre comes
  // back in the body frame at `now`. prior_centre_body_m (e.g. the filter's prediction) breaks ties
  // between equally good consensus sets.
  CircleFit fit(const SectionPose& now,
                const std::optional<Eigen::Vector2d>& prior_centre_body_m = std::nullopt, double now_s = 0.0);

  std::size_t size() const { return state_.count; }
  SweepCircleFitState state() const { return state_; }
  void restore(const SweepCircleFitState& state) { state_ = state; }
  const SweepCircleFitOptions& options() const { return options_; }

 private:
  // Sums over the final inliers that the covariance and the mirror test share.
  struct InlierResiduals {
    Eigen::Matrix3d jtj;  // J^T J of (centre, radius)
    double rss = 0.0;
    std::size_t count = 0;
  };

  // fit()'s steps, in order; each works on the scratch arrays below, point_count entries.
  // The newest samples within window_points and max_age_s into points_ and tau_; returns their count.
  std::size_t load_window(double now_s);
  // MSAC, warm-started from the last fit (which it clears); false when no circle holds the robot.
  bool find_consensus(std::size_t point_count, const Eigen::Vector2d& robot,
                      const std::optional<Eigen::Vector2d>& prior, double now_s, detail::SweepCircle& best,
                      double& best_cost);
  detail::SweepCircle carried_last_fit(std::size_t point_count, double now_s) const;
  // On a failed fit of a full window: the median distance about a free algebraic fit.
  void fallback_median(std::size_t point_count, CircleFit& out);
  std::size_t select_inliers(const detail::SweepCircle& circle, std::size_t point_count);  // count
  detail::SweepCircle algebraic_start(const detail::SweepCircle& best, double best_cost,
                                      std::size_t point_count, const Eigen::Vector2d& robot);
  std::size_t refine_geometric(detail::SweepCircle& circle, std::size_t point_count, CircleFit& out);
  // estimate_drift: moves points_ to `now` by the fitted drift; returns the inlier count.
  std::size_t fit_drift(detail::SweepCircle& circle, std::size_t point_count, Eigen::Vector2d& drift,
                        Eigen::Matrix<double, 5, 5>& drift_normal);
  InlierResiduals inlier_residuals(const detail::SweepCircle& circle, std::size_t point_count,
                                   CircleFit& out);  // sets rms_m and arc_deg
  double residual_sigma(const InlierResiduals& residuals) const;
  Eigen::Matrix2d level_covariance(const InlierResiduals& residuals,
                                   const Eigen::Matrix<double, 5, 5>& drift_normal, double sigma) const;
  void add_mirror_ambiguity(const detail::SweepCircle& circle, std::size_t point_count,
                            const InlierResiduals& residuals, double sigma, const Eigen::Vector2d& robot,
                            CircleFit& out, Eigen::Matrix2d& cov_level) const;
  // Fills out in the body frame at `now` and remembers the fit for the next warm start.
  void to_body(const SectionPose& now, double now_s, const detail::SweepCircle& circle,
               const Eigen::Vector2d& drift, const Eigen::Matrix2d& cov_level, std::size_t point_count,
               CircleFit& out);

  SweepCircleFitOptions options_;
  SweepCircleFitState state_;
  // Scratch (sized once): the window's points in the level frame, and inlier flags.
  std::array<Eigen::Vector2d, SweepCircleFitOptions::kMaxPoints> points_{};
  std::array<bool, SweepCircleFitOptions::kMaxPoints> inlier_{};
  std::array<double, SweepCircleFitOptions::kMaxPoints> angles_{};
  std::array<Eigen::Vector2d, SweepCircleFitOptions::kMaxPoints> directions_{};  // inliers from the centre
  std::array<AngleOrder, SweepCircleFitOptions::kMaxPoints> angle_order_{};      // for their arc
  std::array<double, SweepCircleFitOptions::kMaxPoints> tau_{};                  // t_i - now (s), <= 0
  std::array<Eigen::Vector2d, SweepCircleFitOptions::kMaxPoints> raw_{};         // before drift correction
  std::array<bool, SweepCircleFitOptions::kMaxPoints> was_inlier_{};
};

// Taubin's algebraic circle fit (G. Taubin 1991; Newton form after N. Chernov). nullopt when the
// points are colinear or fewer than 3. Returns (centre, radius). Exposed for tests and tools.
struct AlgebraicCircle {
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
  double radius_m = 0.0;
};
std::optional<AlgebraicCircle> taubin_circle_fit(const Eigen::Vector2d* points_m, const bool* use,
                                                 std::size_t count);

}  // namespace pipescan::core
