// Sections per second of the inspection chain (docs/inspection.md, "Benchmark"): the section fit alone
// (robust circle + taper + ellipse IRLS + profile + metrics) on 40- and 80-point sections, the whole
// chain per section (10 pings into the builder, fit, base, detector), and as the baseline in the same
// run the centre module's Taubin algebraic circle fit on the same points.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "pipescan/core/centre/mounting.h"
#include "pipescan/core/centre/sweep_circle_fit.h"
#include "pipescan/core/inspect/base_diameter.h"
#include "pipescan/core/inspect/defect_detector.h"
#include "pipescan/core/inspect/section_builder.h"
#include "pipescan/core/inspect/section_fit.h"

namespace {

using namespace pipescan::core;
constexpr double kPi = std::numbers::pi;
constexpr std::size_t kSections = 64;

// Noisy oval sections (3 mm noise, 2 % outliers), off-centre, tapering: a realistic mix.
std::vector<Section> make_sections(std::size_t points) {
  std::mt19937 gen(42);
  std::normal_distribution<double> noise(0.0, 0.003);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Section> out(kSections);
  for (std::size_t k = 0; k < kSections; ++k) {
    Section& s = out[k];
    s.index = k;
    s.point_count = s.pings = points;
    const double a = 0.23 * (1.0 + 0.1 * u(gen)), b = 0.23 * 0.23 / a, major = kPi * u(gen);
    const Eigen::Vector2d c(0.02 * u(gen), -0.02 * u(gen));
    for (std::size_t i = 0; i < points; ++i) {
      const double t = 2.0 * kPi * static_cast<double>(i) / static_cast<double>(points);
      const double p = t - major;
      double r = a * b / std::sqrt(std::pow(b * std::cos(p), 2) + std::pow(a * std::sin(p), 2)) + noise(gen);
      r -= 0.01 * static_cast<double>(i) / static_cast<double>(points);
      if (u(gen) < 0.02) r *= 2.0;
      s.points[i].pipe_m = c + r * Eigen::Vector2d(std::sin(t), std::cos(t));
      s.points[i].station_m = 0.27 * static_cast<double>(i) / static_cast<double>(points);
    }
    s.station_m = 0.135;
  }
  return out;
}

void BM_TaubinCircleBaseline(benchmark::State& state) {
  const auto sections = make_sections(static_cast<std::size_t>(state.range(0)));
  std::vector<Eigen::Vector2d> pts(sections[0].point_count);
  std::array<bool, SectionBuilderOptions::kMaxPings> use{};
  use.fill(true);
  std::size_t k = 0;
  for (auto _ : state) {
    const Section& s = sections[k++ % kSections];
    for (std::size_t i = 0; i < s.point_count; ++i) pts[i] = s.points[i].pipe_m;
    auto c = taubin_circle_fit(pts.data(), use.data(), pts.size());
    benchmark::DoNotOptimize(c);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_TaubinCircleBaseline)->Arg(40)->Arg(80);

void BM_SectionFit(benchmark::State& state) {
  const auto sections = make_sections(static_cast<std::size_t>(state.range(0)));
  SectionFitOptions o;
  o.nominal_diameter_m = 0.46;
  SectionFitter fitter(o);
  const SectionBase base{0.46, polygon_area_m2(0.46, 72), BaseSource::Nominal};
  std::size_t k = 0;
  for (auto _ : state) {
    SectionFit f = fitter.fit(sections[k++ % kSections], base);
    benchmark::DoNotOptimize(f.d_mean_m);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));  // items = sections
}
BENCHMARK(BM_SectionFit)->Arg(40)->Arg(80);

// The whole chain, counted per emitted section (a quarter turn: 10 pings of 9 deg).
void BM_PingsToDefects(benchmark::State& state) {
  std::mt19937 gen(7);
  std::normal_distribution<double> noise(0.0, 0.003);
  const Ping360MountingOptions mounting;
  std::vector<SectionPing> pings(4000);
  for (std::size_t k = 0; k < pings.size(); ++k) {
    SectionPing& p = pings[k];
    p.t_s = static_cast<double>(k) / 15.0;
    p.station_m = 0.1 * p.t_s;
    const double head = 2.0 * kPi * static_cast<double>((k * 10) % 400) / 400.0;
    p.beam_clock_body_rad = ping360_beam_clock_angle_rad(mounting, head);
    p.wall_body_m = ping360_wall_point(mounting, head, 0.23 + noise(gen));
    p.centre_body_m = Eigen::Vector2d::Zero();
  }
  SectionBuilder builder;
  SectionFitter fitter;
  BaseDiameterOptions bo;
  bo.nominal_diameter_m = 0.46;
  BaseDiameterTracker base(bo);
  DefectDetector detector;
  std::size_t k = 0, sections = 0;
  for (auto _ : state) {
    for (;;) {
      if (k == pings.size()) {
        k = 0;
        builder.reset();
      }
      if (builder.add(pings[k++])) break;
    }
    SectionFit f = fitter.fit(builder.section(), base.current());
    base.add(f);
    benchmark::DoNotOptimize(detector.update(f).size());
    ++sections;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(sections));
}
BENCHMARK(BM_PingsToDefects);

}  // namespace
