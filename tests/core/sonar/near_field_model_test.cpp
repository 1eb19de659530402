// NearFieldModel and its use in FirstReturnDetector: the ring-down tail's speckle is learnt and no
// longer ranged; a wall rising out of the tail at one range in every ping (a centred pipe) is never
// learnt and stays found; settings are kept apart; memory is bounded.
#include "pipescan/core/sonar/near_field_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "pipescan/core/sonar/first_return_detector.h"
#include "synthetic_profiles.h"

namespace pipescan::core {
namespace {

using testing::make_profile;
using testing::SplitMix64;


// A saturated ring-down over samples 0..39, an exponential tail, +-6 counts of noise, and a bump of
// `height` counts (a rise over 2 samples, flat 4) at `at`, when height > 0.
std::vector<std::uint8_t> tail_ping(std::uint64_t seed, double at, double height, std::size_t n = 666) {
  SplitMix64 rng(seed);
  std::vector<std::uint8_t> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    double v = i < 40 ? 255.0 : 10.0 + 200.0 * std::exp(-(static_cast<double>(i) - 40.0) / 25.0);
    v += static_cast<double>(rng.below(13)) - 6.0;
    const double t = static_cast<double>(i) - at;
    if (height > 0.0 && t >= -1.0 && t < 6.0) v += height * std::min(1.0, 0.5 * (t + 1.0));
    out[i] = static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
  }
  return out;
}

// The tail as real Ping360s give it: Rayleigh-like speckle (an exponential power per block of three
// samples, a pulse), which the trailing window takes for returns, and no wall.
std::vector<std::uint8_t> speckled_tail(std::uint64_t seed, std::size_t n = 666) {
  SplitMix64 rng(seed);
  std::vector<std::uint8_t> out(n);
  double gain = 1.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (i % 3 == 0) gain = -std::log((static_cast<double>(rng.below(1000)) + 0.5) / 1000.0);
    const double v = i < 40 ? 255.0 : 5.0 + gain * 220.0 * std::exp(-(static_cast<double>(i) - 40.0) / 60.0);
    out[i] = static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
  }
  return out;
}

TEST(NearFieldModel, TheTailsSpeckleIsLearntAndNoLongerRanged) {
  // Without the model the speckle's peaks are ranged in nearly every ping; with it, once the setting
  // is warm, in about a third: a track's gate of 30+ samples still holds one over the tail's 98th
  // percentile that often (measured: 264 and 97 of 270).
  FirstReturnDetectorOptions off;
  off.near_field.enabled = false;
  FirstReturnDetector plain(off), learnt;
  int plain_ranged = 0, learnt_ranged = 0;
  const int warm_up = FirstReturnDetectorOptions{}.near_field.gate_warm_up_pings;
  for (int k = 0; k < 300; ++k) {
    const auto samples = speckled_tail(100 + k);
    const auto profile = make_profile(samples);
    const bool ok = learnt.detect(profile).ok();
    if (k < warm_up) continue;
    plain_ranged += plain.detect(profile).ok() ? 1 : 0;
    learnt_ranged += ok ? 1 : 0;
  }
  EXPECT_GE(plain_ranged, 240);
  EXPECT_LE(learnt_ranged, plain_ranged / 2);
}

TEST(NearFieldModel, AWallRisingOutOfTheTailAtOneRangeInEveryPingIsNeverLearnt) {
  // A centred pipe: the wall at the same sample in every ping, whatever the head angle. The model's
  // level is the tail's running minimum, so the wall (a rise) never becomes the near field.
  FirstReturnDetector detector;
  int found = 0;
  for (int k = 0; k < 400; ++k) {
    const auto samples = tail_ping(500 + k, 180.0, 60.0);
    const RangeDetection d = detector.detect(make_profile(samples));
    if (d.ok() && std::abs(*d.bin - 180.0) < 2.0) ++found;
  }
  EXPECT_GE(found, 398);  // all but the first ping (no ping before it had the wall)

  NearFieldModel model;
  for (int k = 0; k < 100; ++k) {
    const auto samples = tail_ping(900 + k, 180.0, 60.0);
    std::vector<double> smoothed(samples.begin(), samples.end());
    model.begin(make_profile(samples), 40);
    model.learn(smoothed, 0, 0);
  }
  const auto samples = tail_ping(1, 180.0, 60.0);
  model.begin(make_profile(samples), 40);
  ASSERT_GT(model.bins(), 400U);
  EXPECT_LT(model.level(185), 60.0) << "the tail's level before the rise plus the margin, under the wall";
  EXPECT_GT(model.level(60), model.level(150)) << "falls along the tail";
}

TEST(NearFieldModel, EachSettingHasItsOwnModelAndWarmsUpAlone) {
  NearFieldModel model;
  const auto samples = tail_ping(7, 150.0, 60.0);
  std::vector<double> smoothed(samples.begin(), samples.end());
  SonarProfile gain0 = make_profile(samples), gain2 = make_profile(samples);
  gain2.gain_setting = 2;
  const int warm_up = NearFieldModelOptions{}.warm_up_pings;
  for (int k = 0; k < warm_up; ++k) {
    model.begin(gain0, 40);
    model.learn(smoothed, 0, 0);
  }
  model.begin(gain0, 40);
  EXPECT_GT(model.bins(), 0U);
  model.begin(gain2, 40);
  EXPECT_EQ(model.bins(), 0U) << "a new setting warms up on its own";
  model.learn(smoothed, 0, 0);
  model.begin(gain0, 40);
  EXPECT_GT(model.bins(), 0U) << "the first setting's model is kept";
}

TEST(NearFieldModel, CountsStayBoundedAndSkippedSamplesAreNotLearnt) {
  NearFieldModelOptions o;
  o.half_life_pings = 8;
  NearFieldModel model(o);
  const auto quiet = tail_ping(3, 0.0, 0.0);
  const auto bumped = tail_ping(3, 300.0, 120.0);
  std::vector<double> q(quiet.begin(), quiet.end()), b(bumped.begin(), bumped.end());
  for (int k = 0; k < 70000; ++k) {  // more pings than a 16-bit count holds
    model.begin(make_profile(quiet), 40);
    model.learn(k % 2 == 0 ? q : b, 295, 310);  // the bump is always skipped
  }
  model.begin(make_profile(quiet), 40);
  EXPECT_LT(model.level(303), 255.0) << "skipped samples never entered the model";
  EXPECT_TRUE(validate(o).empty());
  o.quantile = 1.0;
  EXPECT_FALSE(validate(o).empty());
}

}  // namespace
}  // namespace pipescan::core
