// FirstReturnDetector: sub-bin rising edge on noisy Ping360-like profiles (saturated ring-down,
// decaying tail, speckle-like noise), the first return taken before a stronger multipath copy,
// interference spikes rejected by the track, a double-bounce copy replaced by its first return, a
// faint echo on the ring-down tail found by the trend-compensated floor, bad profiles never given a
// range, no allocation.
#include "pipescan/core/sonar/first_return_detector.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "synthetic_profiles.h"

namespace pipescan::core {
namespace {

using testing::make_profile;
using testing::SplitMix64;

constexpr double kStep = 0.0015;      // make_profile: 2 us samples at 1500 m/s
constexpr double kFadedHeight = 5.0;  // a faded echo's counts over the floor (z about 1)

// A ring-down saturated over samples 0..40 and decaying, a floor of 30 +/- noise counts, and
// echoes: each a rise starting at `edge` (sub-bin) of `height` counts whose half-height crossing
// of the pulse is at edge, flat for 3 samples, then decaying.
struct Echo {
  double edge = 0.0;
  double height = 0.0;
};

std::vector<std::uint8_t> ping(std::uint64_t seed, const std::vector<Echo>& echoes, int noise = 20,
                               std::size_t n = 666) {
  SplitMix64 rng(seed);
  std::vector<std::uint8_t> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    double v = i < 40 ? 255.0 : 30.0 + 225.0 * std::exp(-(static_cast<double>(i) - 40.0) / 35.0);
    v += static_cast<double>(rng.below(2 * noise + 1)) - noise;
    for (const Echo& e : echoes) {
      const double t = static_cast<double>(i) - e.edge;  // the pulse: linear rise over [-1, 1]
      double shape = 0.0;
      if (t >= -1.0 && t < 1.0) shape = 0.5 * (t + 1.0);
      if (t >= 1.0 && t < 4.0) shape = 1.0;
      if (t >= 4.0) shape = std::exp(-(t - 4.0) / 2.0);
      v += e.height * shape;
    }
    out[i] = static_cast<std::uint8_t>(std::clamp(std::lround(v), 0l, 255l));
  }
  return out;
}

TEST(FirstReturnDetector, FindsTheRisingEdgeToASubBin) {
  FirstReturnDetectorOptions o;
  o.track = false;
  FirstReturnDetector detector(o);
  double worst = 0.0, sum = 0.0;
  int n = 0;
  for (int k = 0; k < 60; ++k) {
    const double edge = 150.0 + k * 0.37;
    const auto samples = ping(100 + k, {{edge, 150.0}}, 8);
    const RangeDetection d = detector.detect(make_profile(samples));
    ASSERT_TRUE(d.ok()) << k;
    const double error = *d.bin - edge;
    worst = std::max(worst, std::abs(error));
    sum += error;
    ++n;
    EXPECT_NEAR(*d.range_m, *d.bin * kStep, 1e-12);
    EXPECT_GT(d.confidence, 0.5);
  }
  EXPECT_LT(worst, 1.0);              // the box filter's half-crossing, within a bin everywhere
  EXPECT_LT(std::abs(sum / n), 0.3);  // and without bias (the published mapping: +7 bins)
}

TEST(FirstReturnDetector, TakesTheFirstReturnNotTheStrongerMultipathCopy) {
  FirstReturnDetectorOptions o;
  o.track = false;
  FirstReturnDetector detector(o);
  // A specular wall at 120 bins, its double bounce at 240 twice as strong (a vehicle reflecting
  // more than the wall scatters back) and a far-wall copy at 400.
  const auto samples = ping(7, {{120.0, 90.0}, {240.0, 180.0}, {400.0, 120.0}});
  const RangeDetection d = detector.detect(make_profile(samples));
  ASSERT_TRUE(d.ok());
  EXPECT_NEAR(*d.bin, 120.0, 1.0);
}

TEST(FirstReturnDetector, TheTrackIgnoresInterferenceSpikesBeforeTheWall) {
  FirstReturnDetector detector;
  for (int k = 0; k < 30; ++k) {
    const double edge = 160.0 + 3.0 * std::sin(k * 0.3);
    auto samples = ping(300 + k, {{edge, 120.0}});
    if (k % 3 == 2) {
      // Another source's pulses: 1-3 samples of 200-255 at random ranges, one before the wall.
      samples[110] = samples[111] = 255;
      samples[300] = 230;
      samples[500] = samples[501] = samples[502] = 210;
    }
    const RangeDetection d = detector.detect(make_profile(samples));
    if (k == 0) {
      EXPECT_FALSE(d.ok()) << "a return no ping had before is not reported";
      continue;
    }
    ASSERT_TRUE(d.ok()) << k;
    EXPECT_NEAR(*d.bin, edge, 1.5) << "ping " << k;
  }
  EXPECT_GT(detector.diagnostics().gated, 20u);
}

TEST(FirstReturnDetector, OnePingAloneStartsNoTrack) {
  // A strong return in one ping (a far echo at start-up, a burst of another source), then only the
  // faint wall 2 sigmas high at the same place: the first ping's return is no range (no ping had it
  // before; with report_lone_returns it is reported), and nothing followed it, so the faint returns
  // after it are no wall (the gate would take noise there). After two clear pings
  // (AFaintWallIsFollowedInsideTheGateOnly) the same faint wall is followed.
  for (const bool report_lone : {false, true}) {
    FirstReturnDetectorOptions o;
    o.report_lone_returns = report_lone;
    FirstReturnDetector detector(o);
    int reported = 0;
    for (int k = 0; k < 12; ++k) {
      const double height = k == 0 ? 120.0 : 14.0;
      const RangeDetection d = detector.detect(make_profile(ping(950 + k, {{170.0, height}}, 12)));
      if (k == 0) {
        ASSERT_EQ(d.ok(), report_lone);
        if (report_lone) {
          EXPECT_NEAR(*d.bin, 170.0, 1.5);
        }
      } else if (d.ok()) {
        ++reported;
        EXPECT_GE(d.strength, detector.options().candidate_threshold) << k;  // acquired, not gated
      }
    }
    EXPECT_LE(reported, 2);
    EXPECT_EQ(detector.diagnostics().gated, 0u);
  }
}

TEST(FirstReturnDetector, AFaintWallIsFollowedInsideTheGateOnly) {
  FirstReturnDetector tracked;
  FirstReturnDetectorOptions alone;
  alone.track = false;
  FirstReturnDetector untracked(alone);
  // Two clear pings, then a wall too faint to acquire on its own (about 2 sigmas of the smoothed noise).
  int tracked_ok = 0, alone_near = 0;
  for (int k = 0; k < 20; ++k) {
    const double height = k < 2 ? 120.0 : 14.0;
    const auto samples = ping(900 + k, {{170.0, height}}, 12);
    const RangeDetection t = tracked.detect(make_profile(samples));
    const RangeDetection a = untracked.detect(make_profile(samples));
    if (k >= 2 && t.ok() && std::abs(*t.bin - 170.0) < 3.0) ++tracked_ok;
    if (k >= 2 && a.ok() && std::abs(*a.bin - 170.0) < 3.0) ++alone_near;
  }
  EXPECT_GE(tracked_ok, 15);
  EXPECT_LT(alone_near, tracked_ok / 2) << tracked_ok;
}

TEST(FirstReturnDetector, ADoubleBounceIsReplacedByItsFirstReturn) {
  // One ping each, no history: the wall at 200 too faint to acquire on its own (z ~ 6, under an
  // acquisition threshold of 12), its wall-vehicle-wall copy at exactly twice the range strong
  // (z ~ 30). The acquisition takes the copy; the multipath check puts the range back on the wall.
  FirstReturnDetectorOptions o;
  o.track = false;
  o.acquire_threshold = 12.0;
  o.strong_threshold = 12.0;
  FirstReturnDetectorOptions off = o;
  off.multipath_tolerance_m = 0.0;
  int on_wall = 0, on_copy = 0;
  for (int k = 0; k < 20; ++k) {
    FirstReturnDetector with_check(o), without_check(off);
    const auto samples = ping(1300 + k, {{200.0, 30.0}, {400.0, 150.0}}, 8);
    const RangeDetection a = with_check.detect(make_profile(samples));
    const RangeDetection b = without_check.detect(make_profile(samples));
    if (a.ok() && std::abs(*a.bin - 200.0) < 2.0 && with_check.diagnostics().multipath == 1) ++on_wall;
    if (b.ok() && std::abs(*b.bin - 400.0) < 2.0) ++on_copy;
  }
  EXPECT_GE(on_wall, 18);
  EXPECT_GE(on_copy, 18);
}

TEST(FirstReturnDetector, AFaintEchoOnTheRingDownTailIsFound) {
  // A wall at sample 90, on the ring-down tail (~-1.5 counts per sample, so the 24-sample window's
  // spread is ~11 counts): the trend-compensated floor finds it where the window's plain mean,
  // lagging the tail by ~22 counts, leaves it under the acquisition threshold.
  FirstReturnDetectorOptions o;
  o.track = false;
  FirstReturnDetector trend(o);
  o.ring_down_trend = false;
  FirstReturnDetector plain(o);
  int found_trend = 0, found_plain = 0;
  for (int k = 0; k < 20; ++k) {
    const auto samples = ping(1400 + k, {{90.0, 60.0}}, 4);
    const RangeDetection a = trend.detect(make_profile(samples));
    const RangeDetection b = plain.detect(make_profile(samples));
    if (a.ok() && std::abs(*a.bin - 90.0) < 2.0) ++found_trend;
    if (b.ok() && std::abs(*b.bin - 90.0) < 2.0) ++found_plain;
  }
  EXPECT_GE(found_trend, 18);
  EXPECT_LE(found_plain, 5);
}

TEST(FirstReturnDetector, NoWallIsNoReturn) {
  FirstReturnDetectorOptions o;
  o.track = false;
  FirstReturnDetector detector(o);
  int ranges = 0;
  for (std::uint64_t s = 0; s < 20; ++s) ranges += detector.detect(make_profile(ping(s, {}, 10))).ok();
  EXPECT_LE(ranges, 1);  // the acquisition threshold (4 sigma) lets at most a rare speckle through
}

// A floor clipped at 0, as a Ping360's far field reads: about 3 in 4 samples 0, the rest sparse
// noise of up to ~30 counts (Gaussian noise of 12 counts less an offset of 8). Far half's median
// and MAD are 0 there; its 84th percentile is not. A wall of 60 counts is found in every ping.
std::vector<std::uint8_t> clipped_floor_ping(std::uint64_t seed, const std::vector<Echo>& echoes) {
  SplitMix64 rng(seed);
  std::vector<std::uint8_t> out(1200);
  for (std::size_t i = 0; i < out.size(); ++i) {
    double v = i < 40 ? 255.0 : 225.0 * std::exp(-(static_cast<double>(i) - 40.0) / 35.0);
    double gauss = -6.0;  // the sum of 12 uniforms less 6: unit variance
    for (int u = 0; u < 12; ++u) gauss += static_cast<double>(rng.below(1 << 20)) / (1 << 20);
    v += std::max(0.0, 12.0 * gauss - 8.0);
    for (const Echo& e : echoes) {
      const double t = static_cast<double>(i) - e.edge;
      if (t >= -1.0 && t < 4.0) v += e.height * (t < 1.0 ? 0.5 * (t + 1.0) : 1.0);
    }
    out[i] = static_cast<std::uint8_t>(std::clamp(std::lround(v), 0l, 255l));
  }
  return out;
}

TEST(FirstReturnDetector, SparseNoiseOnAFloorClippedAtZeroIsNoReturn) {
  FirstReturnDetector empty, walled;
  int noise_ranges = 0, wall_found = 0;
  for (int k = 0; k < 40; ++k) {
    noise_ranges += empty.detect(make_profile(clipped_floor_ping(7000 + k, {}))).ok() ? 1 : 0;
    const RangeDetection d = walled.detect(make_profile(clipped_floor_ping(7000 + k, {{400.0, 60.0}})));
    wall_found += d.ok() && std::abs(*d.bin - 400.0) < 2.0 ? 1 : 0;
  }
  EXPECT_LE(noise_ranges, 6);  // 36 of 40 with the far half's MAD alone (0 on this floor)
  EXPECT_GE(wall_found, 39);
}

TEST(FirstReturnDetector, BadProfilesGiveNoRangeAndNeverThrow) {
  FirstReturnDetector detector;
  const std::vector<std::uint8_t> empty;
  const std::vector<std::uint8_t> zeros(666, 0);
  const std::vector<std::uint8_t> saturated(666, 255);
  const std::vector<std::uint8_t> short_one(10, 100);
  const struct {
    const std::vector<std::uint8_t>& samples;
    ProfileFault fault;
  } cases[] = {{empty, ProfileFault::NoSamples},
               {zeros, ProfileFault::AllZeros},
               {saturated, ProfileFault::AllSaturated},
               {short_one, ProfileFault::TooShort}};
  for (const auto& c : cases) {
    const RangeDetection d = detector.detect(make_profile(c.samples));
    EXPECT_EQ(d.status, RangeStatus::BadProfile);
    EXPECT_EQ(d.fault, c.fault);
    EXPECT_FALSE(d.range_m);
    EXPECT_FALSE(d.bin);
  }
  SonarProfile no_scale = make_profile(zeros);
  no_scale.sample_period_s = 0.0;
  EXPECT_EQ(detector.detect(no_scale).fault, ProfileFault::NoRangeScale);
}

// A head scanning at 10 gradians a ping inside an offset pipe: the wall's edge (bins) along the turn.
constexpr double kScanStep_rad = 0.15707963267948966;
double scanned_wall_bin(int k) { return 160.0 + 12.0 * std::sin(k * kScanStep_rad); }
SonarProfile scan_ping(int k, const std::vector<std::uint8_t>& samples) {
  SonarProfile p = make_profile(samples);
  p.angle_rad = std::remainder(k * kScanStep_rad, 2.0 * std::numbers::pi);
  p.t_s = k / 15.0;
  return p;
}
// Two turns of clear echoes: the scan fit of the last turn then predicts the wall.
void scan_two_turns(FirstReturnDetector& detector, int& k) {
  for (; k < 80; ++k) {
    const RangeDetection d =
        detector.detect(scan_ping(k, ping(2000 + k, {{scanned_wall_bin(k), 120.0}}, 10)));
    ASSERT_TRUE(d.ok() || k == 0) << k;  // the first ping's return is no ping's before
  }
  ASSERT_GT(detector.diagnostics().predicted_gates, 30u);
}

TEST(FirstReturnDetector, InsideTheGateAFaintWallWhereTheScanExpectsItBeatsAStrongerReturnOffIt) {
  for (const double prior_sd_m : {0.01, 0.0}) {
    FirstReturnDetectorOptions o;
    o.gate_prior_sd_m = prior_sd_m;
    FirstReturnDetector detector(o);
    int k = 0;
    scan_two_turns(detector, k);
    // The wall faint where the fit expects it, a stronger return 10 bins (15 mm) farther, inside the
    // gate (+-13 bins).
    int on_wall = 0;
    for (int j = 0; j < 20; ++j, ++k) {
      const double wall = scanned_wall_bin(k);
      const RangeDetection d =
          detector.detect(scan_ping(k, ping(3000 + k, {{wall, 30.0}, {wall + 10.0, 70.0}}, 10)));
      ASSERT_TRUE(d.ok()) << k;
      on_wall += std::abs(*d.bin - wall) < 2.0 ? 1 : 0;
    }
    if (prior_sd_m > 0.0)
      EXPECT_GE(on_wall, 19) << "with the scan's prior";
    else
      EXPECT_LE(on_wall, 15) << "the largest z in the gate: the farther return in many pings";
  }
}

// A faded echo (a few counts over a floor of +-10) where the last turn's fit puts the wall is found
// with the predicted gate's lower threshold more often than with the plain gated threshold. Pings of
// noise alone get a noise pick inside the gate with either threshold (a dozen samples compete with
// z > 1), never one off the gate. Each four pings: a clear echo (it keeps the track and the fit),
// two faded ones, a dropout (no echo at all).
TEST(FirstReturnDetector, AFadedEchoWhereTheScanExpectsTheWallPassesThePredictedGatesThreshold) {
  struct Run {
    int faded_on_wall = 0, noise_reported = 0, noise_off_gate = 0;
  };
  auto run = [](double predicted_threshold) {
    FirstReturnDetectorOptions o;
    o.predicted_gated_threshold = predicted_threshold;
    // Three pings in four add no point to the fit, so it lapses at times; then the learnt near field
    // (its 98th percentile of this +-10 floor) rejects faded echoes, which this test is not about.
    o.near_field.enabled = false;
    FirstReturnDetector detector(o);
    Run r;
    int k = 0;
    scan_two_turns(detector, k);
    for (int j = 0; j < 80; ++j, ++k) {
      const double wall = scanned_wall_bin(k);
      const int kind = j % 4;  // 0 clear, 1-2 faded, 3 dropout
      std::vector<Echo> echoes;
      if (kind < 3) echoes.push_back({wall, kind == 0 ? 60.0 : kFadedHeight});
      const RangeDetection d = detector.detect(scan_ping(k, ping(5000 + k, echoes, 10)));
      if (kind == 3) {
        r.noise_reported += d.ok() ? 1 : 0;
        // The gate two pings after a confirmed return (the clear echo confirms; two faded follow),
        // about centres a bin or two apart (the last range carried on, the fit's value), and the
        // reported edge up to gap_bins + 1 before the picked sample.
        const double gate_bins = (o.gate_m + 2.0 * o.gate_growth_m) / kStep + o.gap_bins + 3.0;
        r.noise_off_gate += d.ok() && std::abs(*d.bin - wall) > gate_bins ? 1 : 0;
      } else if (kind > 0) {
        r.faded_on_wall += d.ok() && std::abs(*d.bin - wall) < 3.0 ? 1 : 0;
      }
    }
    return r;
  };
  const Run low = run(FirstReturnDetectorOptions{}.predicted_gated_threshold);
  const Run plain = run(FirstReturnDetectorOptions{}.gated_threshold);
  std::printf(
      "faded echoes on the wall: %d of 40 (%d with the plain threshold); dropouts reported: %d of 20 (%d)\n",
      low.faded_on_wall, plain.faded_on_wall, low.noise_reported, plain.noise_reported);
  EXPECT_GE(low.faded_on_wall, plain.faded_on_wall + 5);
  EXPECT_GE(low.faded_on_wall, 24);
  EXPECT_EQ(low.noise_off_gate, 0);
  EXPECT_EQ(plain.noise_off_gate, 0);
}

TEST(FirstReturnDetector, NoJumpBeyondTheGateWhileTheScanHoldsOneSmoothWall) {
  FirstReturnDetector detector;
  int k = 0;
  scan_two_turns(detector, k);
  // Two pings without the wall (a dropout: nothing in the gate) but with the same strong
  // return far beyond the gate (another source's pulse, a late echo): not taken for the wall.
  for (int j = 0; j < 2; ++j, ++k) {
    const RangeDetection d = detector.detect(scan_ping(k, ping(6000 + k, {{400.0, 200.0}}, 0)));
    if (d.ok()) {
      EXPECT_LT(*d.bin, 250.0) << k;
    }
  }
  EXPECT_EQ(detector.diagnostics().jumps, 0u);
  // The wall back where the scan expects it: found in the gate.
  const RangeDetection d = detector.detect(scan_ping(k, ping(6000 + k, {{scanned_wall_bin(k), 120.0}}, 10)));
  ASSERT_TRUE(d.ok());
  EXPECT_NEAR(*d.bin, scanned_wall_bin(k), 1.5);
}

TEST(FirstReturnDetector, AnInterferenceSpikeAtHalfTheRangeIsNotTakenForTheWallWhileTheScanHolds) {
  // The track on the scanned wall; one ping has another source's spike at exactly half the wall's
  // range, where a wall-vehicle-wall copy's first return would be. One ping alone is no wall (the
  // previous ping had nothing there): the range stays on the wall, and the scan fit stays good.
  FirstReturnDetector detector;
  int k = 0;
  scan_two_turns(detector, k);
  const double wall = scanned_wall_bin(k);
  const RangeDetection spiked =
      detector.detect(scan_ping(k, ping(7000 + k, {{wall, 120.0}, {0.5 * wall, 150.0}}, 10)));
  ++k;
  ASSERT_TRUE(spiked.ok());
  EXPECT_NEAR(*spiked.bin, wall, 1.5);
  EXPECT_EQ(detector.diagnostics().multipath, 0u);
  const std::size_t predicted = detector.diagnostics().predicted_gates;
  for (int j = 0; j < 5; ++j, ++k) {
    const RangeDetection d =
        detector.detect(scan_ping(k, ping(7000 + k, {{scanned_wall_bin(k), 120.0}}, 10)));
    ASSERT_TRUE(d.ok()) << k;
    EXPECT_NEAR(*d.bin, scanned_wall_bin(k), 1.5) << k;
  }
  EXPECT_EQ(detector.diagnostics().predicted_gates, predicted + 5);
  // A return at half the range that the previous ping had too is the first return of a copy: the
  // multipath check still moves the range onto it.
  RangeDetection d;
  for (int j = 0; j < 2; ++j, ++k) {
    const double w = scanned_wall_bin(k);
    d = detector.detect(scan_ping(k, ping(7100 + k, {{0.5 * w, 80.0}, {w, 120.0}}, 10)));
  }
  ASSERT_TRUE(d.ok());
  EXPECT_NEAR(*d.bin, 0.5 * scanned_wall_bin(k - 1), 1.5);
  EXPECT_GE(detector.diagnostics().multipath, 1u);
}

TEST(FirstReturnDetector, AFaintWallIsAcquiredWhenThePingBeforeLastSawIt) {
  // No track: a faint wall (candidate strength, under acquire_threshold) in ping 0, missing in ping
  // 1 (a dropout), faint again in ping 2: ping 2 takes it (two pings agree), pings 0 and 1 have no
  // return.
  FirstReturnDetectorOptions o;
  o.acquire_threshold = 6.0;  // the wall's z (4-5) is a candidate's, not enough alone
  // The rule on its own: these walls sit within a count or two of the far-half level (+-6 counts of
  // uniform noise: its 84th percentile falls between two values), which
  // SparseNoiseOnAFloorClippedAtZeroIsNoReturn tests.
  o.far_noise_sigmas = 0.0;
  FirstReturnDetector detector(o);
  const std::vector<double> heights{23.0, 0.0, 17.0};
  std::vector<RangeDetection> d;
  for (std::size_t k = 0; k < heights.size(); ++k) {
    std::vector<Echo> echoes;
    if (heights[k] > 0.0) echoes.push_back({250.0, heights[k]});
    d.push_back(detector.detect(make_profile(ping(4000 + k, echoes, 6))));
  }
  EXPECT_FALSE(d[0].ok());
  EXPECT_FALSE(d[1].ok());
  ASSERT_TRUE(d[2].ok());
  EXPECT_NEAR(*d[2].bin, 250.0, 1.0);
  EXPECT_LT(d[2].strength, o.acquire_threshold);
}

TEST(FirstReturnDetector, ANearerReturnThatPersistsThreePingsTakesOverTheTrack) {
  // The track on a strong return at 300 (a far wall's echo taken while the near wall was faint);
  // the near wall at 170 comes back from ping 3 at candidate strength (under acquire_threshold, so
  // one ping's support would not move the track) and stays: once three pings in a row have it (its
  // first pings are not all candidates) the track is on it.
  FirstReturnDetectorOptions o;
  o.acquire_threshold = 6.0;  // the near wall's z (3-5) is a candidate's, not an acquisition's
  FirstReturnDetector detector(o);
  for (int k = 0; k < 12; ++k) {
    std::vector<Echo> echoes{{300.0, 120.0}};
    if (k >= 3) echoes.push_back({170.0, 17.0});
    const RangeDetection d = detector.detect(make_profile(ping(5000 + k, echoes, 6)));
    if (k == 0) continue;  // a return no ping had before: not reported
    ASSERT_TRUE(d.ok()) << k;
    if (k <= 3) {
      EXPECT_NEAR(*d.bin, 300.0, 1.0) << k;
    }
    if (k >= 7) {
      EXPECT_NEAR(*d.bin, 170.0, 1.5) << k;
      EXPECT_LT(d.strength, o.acquire_threshold) << k;
    }
  }
}

TEST(FirstReturnDetector, NoAllocationPerProfileUpToCapacity) {
  FirstReturnDetector detector({}, 1200);
  for (std::uint64_t s = 0; s < 30; ++s) detector.detect(make_profile(ping(s, {{200.0, 100.0}}, 20, 1200)));
  EXPECT_EQ(detector.diagnostics().buffer_growths, 0u);
  detector.detect(make_profile(ping(1, {{200.0, 100.0}}, 20, 1500)));
  EXPECT_EQ(detector.diagnostics().buffer_growths, 1u);
  EXPECT_EQ(detector.diagnostics().capacity_samples, 1500u);
}

TEST(FirstReturnDetector, InvalidOptionsNameTheField) {
  FirstReturnDetectorOptions o;
  o.gated_threshold = 5.0;  // above acquire_threshold
  o.predicted_gated_threshold = 4.5;
  o.smoothing_bins = 0;
  const auto errors = validate(o);
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_EQ(errors[0], "FirstReturnDetectorOptions::smoothing_bins = 0: in [1, 63]");
  EXPECT_EQ(errors[1], "FirstReturnDetectorOptions::gated_threshold = 5: <= acquire_threshold");
  EXPECT_EQ(errors[2], "FirstReturnDetectorOptions::predicted_gated_threshold = 4.5: <= acquire_threshold");
  EXPECT_THROW(FirstReturnDetector{o}, std::invalid_argument);
}

}  // namespace
}  // namespace pipescan::core
