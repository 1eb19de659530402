// Cost per update of the centre estimators (docs/centre-estimation.md, "Benchmarks"). Inputs are a
// 0.23 m pipe seen from 5 cm off centre with U(-0.04, 0.04) m noise, precomputed so only the
// estimator is timed. Baseline: BM_TwoPointSolveOnly, the paper's closed form alone.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <numbers>

#include "pipescan/core/centre/beam_covariance.h"
#include "pipescan/core/centre/centre_estimator.h"
#include "pipescan/core/centre/centre_tracker.h"
#include "pipescan/core/centre/centre_filter.h"
#include "pipescan/core/centre/mounting.h"
#include "pipescan/core/centre/sweep_circle_fit.h"
#include "pipescan/core/centre/two_point_centre.h"

namespace {

using namespace pipescan::core;

constexpr double kR = 0.23;
constexpr int kSteps = 40;  // one sweep at 9 deg

struct Inputs {
  std::array<Eigen::Vector2d, kSteps> down;
  std::array<Eigen::Vector2d, kSteps> sweep;
};

const Inputs& inputs() {
  static const Inputs in = [] {
    Inputs v;
    const Eigen::Vector2d centre(0.05, -0.02);
    std::uint64_t s = 99;
    auto noise = [&] {
      s = s * 6364136223846793005ULL + 1442695040888963407ULL;
      return (static_cast<double>(s >> 11) * 0x1.0p-53 - 0.5) * 0.08;
    };
    auto hit = [&](const Eigen::Vector2d& dir) {
      const double pd = -centre.dot(dir);
      return Eigen::Vector2d((-pd + std::sqrt(pd * pd - centre.squaredNorm() + kR * kR)) * dir);
    };
    for (int k = 0; k < kSteps; ++k) {
      v.down[k] = hit({0.0, -1.0}) + Eigen::Vector2d(noise(), noise());
      v.sweep[k] =
          hit(clock_direction(k * 9.0 * std::numbers::pi / 180.0)) + Eigen::Vector2d(noise(), noise());
    }
    return v;
  }();
  return in;
}

void BM_TwoPointSolveOnly(benchmark::State& state) {
  const Inputs& in = inputs();
  TwoPointCentreOptions o;
  int k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(solve_two_point_centre(in.down[k], in.sweep[k], o));
    k = (k + 1) % kSteps;
  }
}
BENCHMARK(BM_TwoPointSolveOnly);

// The paper's per-update work: two-point centre, sigma^2(theta), Kalman update.
void BM_PaperTwoPointPlusFilter(benchmark::State& state) {
  const Inputs& in = inputs();
  TwoPointCentreOptions tp;
  BeamCovarianceOptions cov;
  CentreFilter filter;
  int k = 0;
  for (auto _ : state) {
    const auto s = solve_two_point_centre(in.down[k], in.sweep[k], tp, filter.predicted_centre(0.1125));
    std::optional<CentreMeasurement> z;
    if (s.ok())
      z = CentreMeasurement{*s.centre_body_m, two_point_covariance(s, in.down[k], in.sweep[k], kR, cov)};
    benchmark::DoNotOptimize(filter.update(z, 0.1125));
    k = (k + 1) % kSteps;
  }
}
BENCHMARK(BM_PaperTwoPointPlusFilter);

// Ours' two-point path: propagated (Jacobian) covariance instead of the mixture.
void BM_PropagatedTwoPointPlusFilter(benchmark::State& state) {
  const Inputs& in = inputs();
  TwoPointCentreOptions tp;
  BeamCovarianceOptions cov;
  cov.model = CovarianceModel::Propagated;
  CentreFilter filter;
  int k = 0;
  for (auto _ : state) {
    const auto s = solve_two_point_centre(in.down[k], in.sweep[k], tp, filter.predicted_centre(0.1125));
    std::optional<CentreMeasurement> z;
    if (s.ok())
      z = CentreMeasurement{*s.centre_body_m, two_point_covariance(s, in.down[k], in.sweep[k], kR, cov)};
    benchmark::DoNotOptimize(filter.update(z, 0.1125));
    k = (k + 1) % kSteps;
  }
}
BENCHMARK(BM_PropagatedTwoPointPlusFilter);

// Never starts warm (the cold fit, the baseline of the warm start measured in the same run).
constexpr double kNeverWarm = 2.0;

// One sweep fit over a full window (state.range(0) points: 40 = Ping360 only, 80 = with Ping1D;
// state.range(1) = 1: warm start on, the default; 0: every fit cold).
void BM_SweepCircleFit(benchmark::State& state) {
  const Inputs& in = inputs();
  SweepCircleFitOptions o;
  o.window_points = static_cast<std::size_t>(state.range(0));
  if (state.range(1) == 0) o.warm_start_inlier_fraction = kNeverWarm;
  SweepCircleFitter fitter(o);
  for (std::size_t i = 0; i < o.window_points; ++i) {
    const int k = static_cast<int>(i % kSteps);
    fitter.add(i < kSteps ? in.sweep[k] : in.down[k], SectionPose{});
  }
  for (auto _ : state) benchmark::DoNotOptimize(fitter.fit(SectionPose{}));
}
BENCHMARK(BM_SweepCircleFit)->Args({40, 1})->Args({80, 1})->Args({80, 0});

// Updates `est` with one Ping360 and one Ping1D point each dt_s: `warm_up` untimed, then timed.
void run_updates(benchmark::State& state, CentreEstimator& est, double dt_s, int warm_up) {
  const Inputs& in = inputs();
  int k = 0;
  auto step = [&] {
    CentreEstimatorInput input;
    input.down_wall_body_m = in.down[k];
    input.sweep_wall_body_m = in.sweep[k];
    input.pose = SectionPose{};
    k = (k + 1) % kSteps;
    return est.update(input, dt_s);
  };
  for (int i = 0; i < warm_up; ++i) step();
  for (auto _ : state) benchmark::DoNotOptimize(step());
}

// The whole estimator per update, steady state (ring full).
void BM_EstimatorUpdate(benchmark::State& state) {
  CentreEstimator est(state.range(0) == 0 ? paper_estimator_options(kR) : ours_estimator_options(kR));
  run_updates(state, est, 0.1125, 2 * kSteps);
  state.SetLabel(state.range(0) == 0 ? "paper" : "ours");
}
BENCHMARK(BM_EstimatorUpdate)->Arg(0)->Arg(1);

// The estimator as `track`, `inspect` and `report` run it (ours_tracking_options: 120-point window,
// drift estimated, 6 s age), steady state, one Ping360 and one Ping1D point per update at 15 Hz.
// state.range(0) = 1: warm start (default); 0: cold fits.
void BM_TrackingEstimatorUpdate(benchmark::State& state) {
  CentreEstimatorOptions o = ours_tracking_options(kR);
  if (state.range(0) == 0) o.circle_fit.warm_start_inlier_fraction = kNeverWarm;
  CentreEstimator est(o);
  run_updates(state, est, 1.0 / 15.0, 4 * kSteps);
}
BENCHMARK(BM_TrackingEstimatorUpdate)->Arg(1)->Arg(0);

}  // namespace
