#pragma once
// Discrete Kalman filter over the pipe centre in the body cross-section frame (paper: Step 4c
// "Temporal smoothing"). State: centre (x, z) m and, for ConstantVelocity, its rate m/s. In: a measured
// centre with its covariance (or none: a gap, the variance grows), dt_s, and optionally the robot's own
// displacement since the last update (the centre then moves by minus it). Mahalanobis gating with
// re-acquisition after repeated rejections; status in the estimate, never NaN. Deterministic, allocates
// nothing, not thread-safe. Ours: the displacement input, the gate and the CV model (the paper: RW only).
#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pipescan::core {

enum class MotionModel {
  RandomWalk,        // c_k = c_{k-1} + noise (q m^2/s per axis): the paper's "predicted from the previous"
  ConstantVelocity,  // (c, c_dot) with white acceleration (q m^2/s^3 per axis)
};

std::string_view to_string(MotionModel model);

struct CentreFilterOptions {
  MotionModel model = MotionModel::RandomWalk;
  // q: process noise spectral density per axis. RandomWalk: m^2/s (variance added per second);
  // ConstantVelocity: m^2/s^3 (white acceleration). Higher follows a moving centre faster and smooths
  // less. 0.1 m^2/s suits the paper's estimator (A = 1 m^2), ours uses 0.03; both from the sim2d
  // sweep (docs/centre-estimation.md). > 0.
  double process_noise = 0.1;
  // Rate variance given to a ConstantVelocity filter when a measurement initialises it, (m/s)^2. > 0.
  double initial_velocity_variance_m2_s2 = 0.04;
  // Gate: a measurement whose squared Mahalanobis distance (NIS, 2 dof) exceeds this is rejected.
  // 13.8 is the 99.9 % point of chi^2(2). 0 disables gating. >= 0.
  double gate_nis = 13.8;
  // After this many consecutive rejections the filter re-initialises on the next measurement: the
  // centre really moved (the vehicle was pushed) and the filter must not lock out for ever. >= 1.
  int max_consecutive_rejections = 5;
  // Robot-displacement input: its standard deviation is fraction * |d| + floor (m), added to the
  // centre's variance on every predict that has one. Dead reckoning from commands is rough: 0.3. >= 0.
  double displacement_noise_fraction = 0.3;
  double displacement_noise_floor_m = 0.0;
  // Centre variances never grow past this during a gap, m^2 (a centre more than r away is outside the
  // pipe anyway). > 0.
  double max_variance_m2 = 1.0;
};

// Empty when valid; otherwise one "CentreFilterOptions::field = value: rule" per broken rule.
std::vector<std::string> validate(const CentreFilterOptions& options);

struct CentreMeasurement {
  Eigen::Vector2d centre_body_m = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance_m2 = Eigen::Matrix2d::Identity();  // symmetric positive definite
};

enum class CentreUpdate {
  Uninitialised,  // no measurement has arrived yet: the estimate is meaningless (initialised = false)
  Initialised,    // this measurement started the filter
  Fused,          // predicted, then corrected by the measurement
  Predicted,      // no measurement: prediction only, variance grew
  Gated,          // the measurement failed the gate; prediction only
  Reacquired,     // max_consecutive_rejections reached: re-initialised on this measurement
  InvalidInput,   // dt_s negative/non-finite, or a non-finite measurement/covariance: state unchanged
};

std::string_view to_string(CentreUpdate update);

struct CentreEstimate {
  bool initialised = false;
  CentreUpdate update = CentreUpdate::Uninitialised;
  Eigen::Vector2d centre_body_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_body_m_s = Eigen::Vector2d::Zero();  // zero for RandomWalk
  Eigen::Matrix2d covariance_m2 = Eigen::Matrix2d::Identity();  // of centre_body_m
  // Squared Mahalanobis distance of the last measurement (Fused, Gated); 0 otherwise.
  double nis = 0.0;
};

// Everything the filter remembers: copy it out with state(), put it back with restore() (playback seeks).
struct CentreFilterState {
  bool initialised = false;
  int consecutive_rejections = 0;
  Eigen::Vector4d x = Eigen::Vector4d::Zero();  // (c_x, c_z, v_x, v_z)
  Eigen::Matrix4d p = Eigen::Matrix4d::Identity();
};

class CentreFilter {
 public:
  // Throws std::invalid_argument when validate(options) is not empty.
  explicit CentreFilter(const CentreFilterOptions& options = {});

  // Uninitialised: the next measurement starts the filter.
  void reset();
  // Start from a known centre and covariance (velocity as given; zero for RandomWalk).
  void reset(const CentreEstimate& initial);

  // Predict over dt_s (moving the centre by -robot_displacement_body_m if given), then gate and fuse z.
  CentreEstimate update(const std::optional<CentreMeasurement>& z, double dt_s,
                        const std::optional<Eigen::Vector2d>& robot_displacement_body_m = std::nullopt);

  // One wall point (body frame, m) of a pipe of radius_m, as a scalar measurement of the centre:
  // ||point - c|| = radius_m with variance variance_m2, linearised at the current centre (no time
  // passes). Rejected (false, nothing changes) when uninitialised, non-finite, at the centre, or when
  // its squared normalised innovation exceeds gate_nis (1 dof; 0 disables).
  bool update_wall_point(const Eigen::Vector2d& point_body_m, double radius_m, double variance_m2,
                         double gate_nis);

  // The current estimate without advancing time.
  CentreEstimate estimate() const;
  // The centre predicted dt_s ahead (for candidate selection before update()); nullopt if uninitialised.
  std::optional<Eigen::Vector2d> predicted_centre(
      double dt_s, const std::optional<Eigen::Vector2d>& robot_displacement_body_m = std::nullopt) const;

  CentreFilterState state() const { return state_; }
  void restore(const CentreFilterState& state) { state_ = state; }
  const CentreFilterOptions& options() const { return options_; }

 private:
  void predict(double dt_s, const std::optional<Eigen::Vector2d>& robot_displacement_body_m);
  void initialise(const CentreMeasurement& z);
  CentreEstimate make_estimate(CentreUpdate update, double nis) const;
  // P <- ikh P ikh^T + gain_r_gain_t (Joseph form, ikh = I - K H), symmetrised.
  void joseph_correct(const Eigen::Matrix4d& ikh, const Eigen::Matrix4d& gain_r_gain_t);

  CentreFilterOptions options_;
  CentreFilterState state_;
};

}  // namespace pipescan::core
