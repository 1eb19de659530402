// Tests of the Ping360 acoustic model: device settings rules, echo placement, saturation,
// ring-down shape, noise floor, determinism, bad pings, multipath, head stepping.
#include "pipescan/sim/ping360_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace pipescan::sim {
namespace {

// A vehicle on the axis of the straight default pipe, level, at station 5 m.
VehiclePose centred_pose(double x = 0.0, double z = 0.0) {
  VehiclePose p;
  p.position_world_m = Eigen::Vector3d(x, 5.0, z);
  return p;
}

// Echo only: no ring-down, noise, speckle, multipath or baseline.
Ping360Options clean_options() {
  Ping360Options o;
  o.ringdown_amplitude = 0.0;
  o.noise_sigma = 0.0;
  o.baseline_offset = 0.0;
  o.speckle = 0.0;
  o.vehicle_multipath_gain = 0.0;
  o.wall_reflection_coefficient = 0.0;
  return o;
}

std::vector<std::uint8_t> render(Ping360Model& model, const PipeModel& pipe, const VehiclePose& pose,
                                 int angle, Ping360Truth* truth = nullptr) {
  std::vector<std::uint8_t> out(static_cast<std::size_t>(model.settings().number_of_samples));
  const Ping360Truth t = model.render(pipe, pose, angle, out);
  if (truth) *truth = t;
  return out;
}

double percentile(std::vector<std::uint8_t> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

TEST(Ping360Settings, FollowPingViewersRuleForRange) {
  // research/ping-formats.md §4: 1 m -> N 666, 80 ticks, 5 us; 2 m -> 1200, 88, 11 us.
  const Ping360Settings one = ping360_settings_for_range(1.0, 1500.0);
  EXPECT_EQ(one.number_of_samples, 666);
  EXPECT_EQ(one.sample_period_ticks, 80);
  EXPECT_EQ(one.transmit_duration_us, 5);
  const Ping360Settings two = ping360_settings_for_range(2.0, 1500.0);
  EXPECT_EQ(two.number_of_samples, 1200);
  EXPECT_EQ(two.sample_period_ticks, 88);
  EXPECT_EQ(two.transmit_duration_us, 11);
  // The table of real logs: 10 m -> 444 ticks, 53 us; 60 m -> 2666 ticks, 320 us.
  EXPECT_EQ(ping360_settings_for_range(10.0, 1500.0).sample_period_ticks, 444);
  EXPECT_EQ(ping360_settings_for_range(10.0, 1500.0).transmit_duration_us, 53);
  EXPECT_EQ(ping360_settings_for_range(60.0, 1500.0).sample_period_ticks, 2666);
  EXPECT_EQ(ping360_settings_for_range(60.0, 1500.0).transmit_duration_us, 320);
}

TEST(Ping360Model, EchoOnsetIsAtTheTrueRangeAtHighSnr) {
  const PipeModel pipe(PipeOptions{});
  Ping360Options o = clean_options();
  o.rays_out_of_plane = 1;  // a pencil beam: one range
  o.rays_in_plane = 1;
  for (const Eigen::Vector2d& offset : {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.06, -0.04)}) {
    Ping360Model model(o, 1500.0, 7);
    const double range_step = 0.5 * 1500.0 * model.settings().sample_period_s();
    for (int angle = 0; angle < 400; angle += 25) {
      Ping360Truth truth;
      const auto p = render(model, pipe, centred_pose(offset.x(), offset.y()), angle, &truth);
      ASSERT_TRUE(truth.wall_range_m);
      const int peak = *std::max_element(p.begin(), p.end());
      ASSERT_GT(peak, 100) << "angle " << angle;
      const auto onset =
          std::find_if(p.begin(), p.end(), [&](std::uint8_t v) { return v >= peak / 2; }) - p.begin();
      EXPECT_NEAR(static_cast<double>(onset), *truth.wall_range_m / range_step, 2.0) << "angle " << angle;
    }
  }
}

TEST(Ping360Model, FullBeamEchoStillStartsAtTheBeamCentreRange) {
  const PipeModel pipe(PipeOptions{});
  Ping360Model model(clean_options(), 1500.0, 7);
  const double range_step = 0.5 * 1500.0 * model.settings().sample_period_s();
  Ping360Truth truth;
  const auto p = render(model, pipe, centred_pose(0.03, 0.02), 120, &truth);
  const int peak = *std::max_element(p.begin(), p.end());
  const auto onset =
      std::find_if(p.begin(), p.end(), [&](std::uint8_t v) { return v >= peak / 2; }) - p.begin();
  EXPECT_NEAR(static_cast<double>(onset), *truth.wall_range_m / range_step, 2.0);
}

TEST(Ping360Model, StrongEchoSaturatesAt255) {
  const PipeModel pipe(PipeOptions{});
  Ping360Options o = clean_options();
  o.gain_setting = 2;
  Ping360Model model(o, 1500.0, 3);
  const auto p = render(model, pipe, centred_pose(), 200);
  EXPECT_GE(std::count(p.begin(), p.end(), 255), 3);
}

TEST(Ping360Model, RingDownIsSaturatedThenDecaysLikeTheRealDevice) {
  // Real 1 m, gain 0 logs (docs/simulator.md): sample 0 ~70, 255 from sample ~6 to ~33, median
  // below 50 at ~180 and below 20 at ~220 samples.
  const PipeModel pipe(PipeOptions{});
  Ping360Options o;
  o.echo_level = 0.0;  // ring-down and noise only
  Ping360Model model(o, 1500.0, 11);
  std::vector<std::vector<std::uint8_t>> pings;
  for (int k = 0; k < 51; ++k) pings.push_back(render(model, pipe, centred_pose(), 10 * k));
  auto median_at = [&](std::size_t i) {
    std::vector<std::uint8_t> v;
    for (const auto& p : pings) v.push_back(p[i]);
    return percentile(v, 0.5);
  };
  EXPECT_NEAR(median_at(0), 70.0, 25.0);
  for (std::size_t i = 8; i < 30; ++i) EXPECT_EQ(median_at(i), 255.0) << i;
  std::size_t below50 = 0, below20 = 0;
  while (median_at(below50) >= 50 || below50 < 10) ++below50;
  while (median_at(below20) >= 20 || below20 < 10) ++below20;
  EXPECT_NEAR(static_cast<double>(below50), 180.0, 30.0);
  EXPECT_NEAR(static_cast<double>(below20), 221.0, 35.0);
}

TEST(Ping360Model, NoiseFloorMatchesTheRealLogsPercentiles) {
  // Real 1 m / 2 m gain-0 floor: median 0, p90 7..9, p99 20..24, about 70 % zeros.
  const PipeModel pipe(PipeOptions{});
  Ping360Options o;
  o.echo_level = 0.0;
  Ping360Model model(o, 1500.0, 5);
  std::vector<std::uint8_t> tail;
  for (int k = 0; k < 40; ++k) {
    const auto p = render(model, pipe, centred_pose(), 10 * k);
    tail.insert(tail.end(), p.begin() + 450, p.end());
  }
  EXPECT_EQ(percentile(tail, 0.5), 0.0);
  EXPECT_NEAR(percentile(tail, 0.9), 7.0, 3.0);
  EXPECT_NEAR(percentile(tail, 0.99), 21.0, 6.0);
  const double zeros =
      static_cast<double>(std::count(tail.begin(), tail.end(), 0)) / static_cast<double>(tail.size());
  EXPECT_NEAR(zeros, 0.70, 0.06);
}

TEST(Ping360Model, SameSeedGivesIdenticalProfilesAndAnotherSeedDoesNot) {
  const PipeModel pipe(PipeOptions{});
  Ping360Model a(Ping360Options{}, 1500.0, 42), b(Ping360Options{}, 1500.0, 42),
      c(Ping360Options{}, 1500.0, 43);
  for (int k = 0; k < 10; ++k) {
    const auto pa = render(a, pipe, centred_pose(0.02, 0.01), 10 * k);
    const auto pb = render(b, pipe, centred_pose(0.02, 0.01), 10 * k);
    const auto pc = render(c, pipe, centred_pose(0.02, 0.01), 10 * k);
    EXPECT_EQ(pa, pb) << "ping " << k;
    EXPECT_NE(pa, pc) << "ping " << k;
  }
}

TEST(Ping360Model, DropoutPingHasNoEcho) {
  const PipeModel pipe(PipeOptions{});
  Ping360Options o = clean_options();
  o.dropout_rate = 1.0;
  Ping360Model model(o, 1500.0, 1);
  Ping360Truth truth;
  const auto p = render(model, pipe, centred_pose(), 100, &truth);
  EXPECT_TRUE(truth.dropout);
  EXPECT_TRUE(truth.wall_range_m);  // the wall is still there; the device just heard nothing
  EXPECT_EQ(*std::max_element(p.begin(), p.end()), 0);
}

TEST(Ping360Model, InterferencePingCarriesSpikesBeyondTheWall) {
  const PipeModel pipe(PipeOptions{});
  Ping360Options o = clean_options();
  o.interference_rate = 1.0;
  o.interference_spikes = 30;
  Ping360Model model(o, 1500.0, 1);
  Ping360Truth truth;
  const auto p = render(model, pipe, centred_pose(), 100, &truth);
  EXPECT_TRUE(truth.interference);
  // The clean echo ends well before sample 400 (0.6 m); spikes land all over the profile.
  EXPECT_GT(std::count_if(p.begin() + 400, p.end(), [](std::uint8_t v) { return v >= 80; }), 0);
}

TEST(Ping360Model, SpecularWallGivesADoubleBounceAtTwiceTheRange) {
  const PipeModel pipe(PipeOptions{});
  Ping360Options o = clean_options();
  o.lambert_weight = 0.1;
  o.specular_weight = 1.0;
  o.vehicle_multipath_gain = 0.5;
  o.echo_level = 150.0;
  Ping360Model model(o, 1500.0, 1);
  const double step = 0.5 * 1500.0 * model.settings().sample_period_s();
  Ping360Truth truth;
  const auto p = render(model, pipe, centred_pose(), 0, &truth);
  const auto first = static_cast<std::size_t>(*truth.wall_range_m / step);
  const auto second = static_cast<std::size_t>(2.0 * *truth.wall_range_m / step);
  const auto peak_near = [&](std::size_t i) {
    return *std::max_element(p.begin() + i - 3, p.begin() + i + 8);
  };
  EXPECT_GT(peak_near(first), 50);
  EXPECT_GT(peak_near(second), 5);
  EXPECT_LT(peak_near(second), peak_near(first));
  EXPECT_EQ(*std::max_element(p.begin() + first + 30, p.begin() + second - 10), 0);
}

TEST(Ping360Model, GainScalesTheFloorAndTheEcho) {
  const PipeModel pipe(PipeOptions{});
  Ping360Options o;
  o.echo_level = 0.0;
  o.gain_setting = 2;
  Ping360Model model(o, 1500.0, 5);
  std::vector<std::uint8_t> tail;
  for (int k = 0; k < 40; ++k) {
    const auto p = render(model, pipe, centred_pose(), 10 * k);
    tail.insert(tail.end(), p.begin() + 450, p.end());
  }
  // Real gain-2 floor: p90 ~30, p99 ~76.
  EXPECT_NEAR(percentile(tail, 0.9), 31.0, 10.0);
  EXPECT_NEAR(percentile(tail, 0.99), 80.0, 20.0);
}

TEST(Ping360Model, HeadAngleMapsToTheConfiguredBodyDirection) {
  Ping360Options o;  // zero = 12 o'clock (up), clockwise seen from behind
  const Ping360Model model(o, 1500.0, 1);
  EXPECT_NEAR(model.beam_body(0).z(), 1.0, 1e-12);
  EXPECT_NEAR(model.beam_body(100).x(), 1.0, 1e-12);   // 3 o'clock: starboard
  EXPECT_NEAR(model.beam_body(200).z(), -1.0, 1e-12);  // down
  EXPECT_NEAR(model.beam_body(300).x(), -1.0, 1e-12);  // 9 o'clock: port
  o.head_zero_clock_h = 6.0;  // Ping Viewer's convention: raw 200 up
  const Ping360Model viewer(o, 1500.0, 1);
  EXPECT_NEAR(viewer.beam_body(200).z(), 1.0, 1e-12);
}

TEST(Ping360Model, RejectsInvalidOptionsNamingTheField) {
  Ping360Options o;
  o.gain_setting = 3;
  const auto errors = validate(o);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0], "Ping360Options::gain_setting = 3: must be 0, 1 or 2");
  EXPECT_THROW(Ping360Model(o, 1500.0, 1), std::invalid_argument);
}

TEST(Ping360Model, RenderRejectsAWrongBufferSize) {
  const PipeModel pipe(PipeOptions{});
  Ping360Model model(Ping360Options{}, 1500.0, 1);
  std::vector<std::uint8_t> small(10);
  EXPECT_THROW(model.render(pipe, centred_pose(), 0, small), std::invalid_argument);
}

}  // namespace
}  // namespace pipescan::sim
