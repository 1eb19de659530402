#pragma once
// Offline centre for the sections: a fixed-lag Kalman smoother of the vehicle's offset in the pipe
// (with the IMU's velocity changes when there is one) and the wall's low orders (mean radius,
// harmonics 2..5): the centre explains only a rigid shift. Pings come out `lag_rad` of head rotation
// late, in order, each with its centre's posterior covariance; finish() flushes the rest. lag 0 passes
// the causal centre through (the live module). Fixed capacity, no allocation per ping. docs/inspection.md.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "pipescan/core/inspect/section_builder.h"

namespace pipescan::core {

struct CentreSmootherOptions {
  // Head rotation seen after a ping before its centre is final, rad: one turn sees every wall angle
  // once more. 0 = off: each ping keeps its causal centre. [0, 4 pi].
  double lag_rad = 6.283185307179586;
  // Radial noise of one wall point about the wall model, m (range extraction, beam footprint). > 0.
  double range_sd_m = 0.01;
  // The vehicle's wander about the pipe axis, a damped oscillator (damping 1/sqrt 2): its stationary sd,
  // m, and its period, s. > 0.
  double offset_sd_m = 0.05;
  double wander_period_s = 10.0;
  // true: a log's depth record sets wander_period_s (core/nav/wander_period.h) when it can be measured;
  // the vertical sway is taken to have the lateral's time scale.
  bool wander_period_from_depth = true;
  // Noise of the depth sensor at a ping, m; the depth sees the vertical wander at every ping. > 0.
  double depth_sd_m = 0.003;
  // Change of the pipe axis's depth over 1 m of pipe, m (slopes and vertical bends). > 0.
  double axis_depth_walk_m = 0.005;
  // Change of the mean wall radius over 1 m of pipe, m (a constriction's ramp). > 0.
  double radius_walk_m = 0.05;
  // Change of each shape harmonic (orders 2..5) over 1 m of pipe, m (an oval's ramp). > 0.
  double shape_walk_m = 0.02;
  // Points whose innovation exceeds this many sigmas count less (Huber): a dent moves the centre
  // little. > 0.
  double gate_sigmas = 2.5;
  // Prior sd of the first offset and mean radius, m. > 0.
  double initial_sd_m = 0.1;
  // With the IMU (SectionPing::accel_level_m_s2): each ping's velocity change is measured, with the
  // noise of this density (the accelerometer's, the attitude's times g, and the turning frame's terms
  // the model leaves out), m/s^2/sqrt(Hz), less a
  // bias per axis (the sensor's and gravity through an attitude error) that starts at
  // accel_bias_sd_m_s2 and walks by accel_bias_walk_m_s2 per sqrt(s). false: the IMU is ignored. > 0.
  bool use_accel = true;
  double accel_noise_m_s2 = 0.03;
  double accel_bias_sd_m_s2 = 0.06;
  double accel_bias_walk_m_s2 = 0.002;
};
std::vector<std::string> validate(const CentreSmootherOptions& options);  // empty = valid

template <class V>
void visit_fields(V& v, CentreSmootherOptions& o) {
  v("lag_rad", o.lag_rad);
  v("range_sd_m", o.range_sd_m);
  v("offset_sd_m", o.offset_sd_m);
  v("wander_period_s", o.wander_period_s);
  v("wander_period_from_depth", o.wander_period_from_depth);
  v("depth_sd_m", o.depth_sd_m);
  v("axis_depth_walk_m", o.axis_depth_walk_m);
  v("radius_walk_m", o.radius_walk_m);
  v("shape_walk_m", o.shape_walk_m);
  v("gate_sigmas", o.gate_sigmas);
  v("initial_sd_m", o.initial_sd_m);
  v("use_accel", o.use_accel);
  v("accel_noise_m_s2", o.accel_noise_m_s2);
  v("accel_bias_sd_m_s2", o.accel_bias_sd_m_s2);
  v("accel_bias_walk_m_s2", o.accel_bias_walk_m_s2);
}

// The filter's state: offset of the pipe centre from the body origin in the level frame (x, z), its
// velocity, the IMU's bias, the velocity at the previous ping, the pipe axis's depth, the mean radius
// and the (cos, sin) pairs of harmonics 2..kMaxOrder.
inline constexpr int kSmootherMaxOrder = 5;
inline constexpr int kSmootherStates = 10 + 2 * (kSmootherMaxOrder - 1);
using SmootherVector = Eigen::Matrix<double, kSmootherStates, 1>;
using SmootherMatrix = Eigen::Matrix<double, kSmootherStates, kSmootherStates>;

// One scalar measurement of a ping (the depth, the wall point): what the backward pass needs of it.
struct SmootherUpdate {
  SmootherVector jacobian = SmootherVector::Zero();  // h
  SmootherVector gain = SmootherVector::Zero();      // K = P h / S
  double weighted_innovation = 0.0;                  // innovation / S
  double inverse_s = 0.0;                            // 1 / S
};

// One ping waiting for its look-ahead: the filter's prior, its measurements and the step that led to
// it, for the modified Bryson-Frazier backward pass of the mean and covariance (no matrix inversion).
struct SmootherEntry {
  SectionPing ping;
  double rotation_rad = 0.0;  // cumulative head rotation at this ping
  bool started = false;       // false: before the first wall point (passed through)
  SmootherVector predicted = SmootherVector::Zero();
  SmootherMatrix predicted_cov = SmootherMatrix::Zero();
  Eigen::Matrix2d wander =
      Eigen::Matrix2d::Identity();          // each axis's (offset, velocity) step; see motion_step
  std::array<SmootherUpdate, 4> updates{};  // depth, wall, the IMU's two axes
  int update_count = 0;
};

// Everything the smoother remembers: the pings not yet out and the filter's newest posterior. The ring
// (about 4.5 MB) is on the heap, allocated once by the constructor.
struct CentreSmootherState {
  static constexpr std::size_t kCapacity = SectionBuilderOptions::kMaxPings;
  std::vector<SmootherEntry> ring = std::vector<SmootherEntry>(kCapacity);
  std::size_t head = 0, count = 0;  // ring[head - count .. head - 1], oldest first
  double cumulative_rad = 0.0;
  std::optional<double> last_clock_rad;
  bool started = false;
  SmootherVector mean = SmootherVector::Zero();  // of the newest entry, after its measurements
  SmootherMatrix covariance = SmootherMatrix::Zero();
};

class CentreSmoother {
 public:
  explicit CentreSmoother(const CentreSmootherOptions& options = {});  // throws std::invalid_argument
  // Adds a ping; returns how many pings are ready (read them with ready(k), k < the count).
  std::size_t add(const SectionPing& ping);
  // After the last ping: every ping not yet out.
  std::size_t finish();
  const SectionPing& ready(std::size_t k) const { return out_[k]; }

  const CentreSmootherState& state() const { return state_; }
  void restore(const CentreSmootherState& state) { state_ = state; }

 private:
  SmootherEntry& entry(std::size_t k) { return state_.ring[index(k)]; }
  std::size_t index(std::size_t k) const;  // ring position of the k-th oldest ping
  void start(SmootherEntry& e);
  void predict(SmootherEntry& to, double dt_s, double ds_m);
  void update_accel(SmootherEntry& e, double dt_s);
  void update_wall(SmootherEntry& e);
  void update_depth(SmootherEntry& e);
  // A scalar measurement (Jacobian h, innovation, noise variance) into the newest posterior; kept in e.
  void apply(SmootherEntry& e, const SmootherVector& h, double innovation, double noise_var);
  // Backward pass over the whole ring, then the oldest `n` pings out at out_[at..]; returns at + n.
  std::size_t release(std::size_t n, std::size_t at);
  static void back_through_update(const SmootherUpdate& u, SmootherMatrix& information);
  static void back_through_transition(const Eigen::Matrix2d& t, SmootherVector& adjoint,
                                      SmootherMatrix& information);
  CentreSmootherOptions options_;
  CentreSmootherState state_;
  std::vector<SmootherVector> smoothed_ = std::vector<SmootherVector>(CentreSmootherState::kCapacity);
  std::vector<Eigen::Matrix2d> smoothed_cov_ = std::vector<Eigen::Matrix2d>(CentreSmootherState::kCapacity);
  std::vector<SectionPing> out_ = std::vector<SectionPing>(CentreSmootherState::kCapacity);
};

}  // namespace pipescan::core
