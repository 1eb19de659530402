#include "pipescan/core/centre/sweep_circle_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace pipescan::core {
namespace {

constexpr double kR = 0.23;
constexpr double kPi = std::numbers::pi;

struct Lcg {
  std::uint64_t s;
  double uniform() {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(s >> 11) * 0x1.0p-53;
  }
};

// n points of a circle of radius kR centred at `centre` (body frame), every third one (30 %) an
// outlier pulled 0.08..0.2 m inwards (multipath, fouling), the rest with U(-0.01, 0.01) noise.
void add_point(SweepCircleFitter& fitter, const Eigen::Vector2d& centre, double a, bool outlier, Lcg& rng) {
  Eigen::Vector2d p = centre + kR * Eigen::Vector2d(std::sin(a), std::cos(a));
  p += Eigen::Vector2d(rng.uniform() - 0.5, rng.uniform() - 0.5) * 0.02;
  if (outlier) p -= (0.08 + 0.12 * rng.uniform()) * (p - centre).normalized();
  fitter.add(p, SectionPose{});
}

void fill(SweepCircleFitter& fitter, const Eigen::Vector2d& centre, int n, bool outliers, Lcg& rng) {
  for (int i = 0; i < n; ++i) add_point(fitter, centre, 2 * kPi * i / n, outliers && i % 10 < 3, rng);
}

TEST(SweepCircleFit, RecoversCentreWithThirtyPercentOutliers) {
  SweepCircleFitOptions o;
  o.window_points = 60;
  SweepCircleFitter fitter(o);
  Lcg rng{42};
  const Eigen::Vector2d centre(0.06, -0.04);
  fill(fitter, centre, 60, true, rng);
  const CircleFit fit = fitter.fit(SectionPose{});
  ASSERT_EQ(fit.status, CircleFitStatus::Ok);
  EXPECT_NEAR((fit.centre_body_m - centre).norm(), 0.0, 0.005);
  EXPECT_EQ(fit.inliers, 42u);
  EXPECT_GT(fit.arc_deg, 300.0);
  EXPECT_LT(fit.mirror_probability, 1e-6);
}

TEST(SweepCircleFit, FreeRadiusIsRecoveredWithOutliers) {
  SweepCircleFitOptions o;
  o.window_points = 60;
  o.radius_m.reset();
  o.consensus_iterations = 200;
  SweepCircleFitter fitter(o);
  Lcg rng{3};
  const Eigen::Vector2d centre(-0.05, 0.02);
  fill(fitter, centre, 60, true, rng);
  const CircleFit fit = fitter.fit(SectionPose{});
  ASSERT_EQ(fit.status, CircleFitStatus::Ok);
  EXPECT_NEAR(fit.radius_m, kR, 0.005);
  EXPECT_NEAR((fit.centre_body_m - centre).norm(), 0.0, 0.006);
}

TEST(SweepCircleFit, MotionCompensationPutsPointsInTheCurrentBodyFrame) {
  // The robot climbs 0.1 m and slides 0.05 m to starboard while it scans; the centre stays put in the
  // section frame, at (0, 0). The fit must come back relative to the robot's final position.
  SweepCircleFitOptions o;
  o.window_points = 40;
  SweepCircleFitter fitter(o);
  for (int i = 0; i < 40; ++i) {
    const double a = 2 * kPi * i / 40;
    const Eigen::Vector2d robot(-0.05 + 0.05 * i / 39.0, -0.1 + 0.1 * i / 39.0);
    const Eigen::Vector2d wall = kR * Eigen::Vector2d(std::sin(a), std::cos(a));
    const double roll = 0.1 * std::sin(a);
    fitter.add(level_to_body(wall - robot, roll), SectionPose{robot, roll});
  }
  const CircleFit fit = fitter.fit(SectionPose{Eigen::Vector2d(0.0, 0.0), 0.0});
  ASSERT_EQ(fit.status, CircleFitStatus::Ok);
  EXPECT_NEAR(fit.centre_body_m.norm(), 0.0, 1e-6);
  EXPECT_LT(fit.rms_m, 1e-6);
}

TEST(SweepCircleFit, TaubinIsExactOnAPerfectCircle) {
  std::array<Eigen::Vector2d, 5> pts;
  for (int i = 0; i < 5; ++i)
    pts[i] = Eigen::Vector2d(0.3, -0.2) + 0.5 * Eigen::Vector2d(std::cos(i), std::sin(i));
  const auto c = taubin_circle_fit(pts.data(), nullptr, pts.size());
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->radius_m, 0.5, 1e-9);
  EXPECT_NEAR((c->centre_m - Eigen::Vector2d(0.3, -0.2)).norm(), 0.0, 1e-9);
  std::array<Eigen::Vector2d, 3> line{Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1), Eigen::Vector2d(2, 2)};
  EXPECT_FALSE(taubin_circle_fit(line.data(), nullptr, 3));
}

TEST(SweepCircleFit, TooFewPointsAndShortArcsAreReported) {
  SweepCircleFitter fitter;
  fitter.add({0.0, -kR}, {});
  fitter.add({0.05, -kR}, {});
  EXPECT_EQ(fitter.fit({}).status, CircleFitStatus::TooFewPoints);
  SweepCircleFitter arc;
  for (int i = 0; i < 5; ++i) {
    const double a = kPi + 0.02 * i;  // 4.6 deg of the bottom of a centred pipe
    arc.add(kR * Eigen::Vector2d(std::sin(a), std::cos(a)), {});
  }
  const CircleFit fit = arc.fit({});
  EXPECT_EQ(fit.status, CircleFitStatus::SmallArc);
}

TEST(SweepCircleFit, RingBufferKeepsTheNewestPointsAndRestores) {
  SweepCircleFitOptions o;
  o.window_points = 40;
  SweepCircleFitter fitter(o);
  Lcg rng{1};
  fill(fitter, Eigen::Vector2d(0.1, 0.1), 40, false, rng);   // an old position of the pipe
  fill(fitter, Eigen::Vector2d(0.0, 0.0), 200, false, rng);  // wraps the 128-point ring
  EXPECT_EQ(fitter.size(), SweepCircleFitOptions::kMaxPoints);
  const SweepCircleFitState saved = fitter.state();
  const CircleFit a = fitter.fit({});
  EXPECT_NEAR(a.centre_body_m.norm(), 0.0, 0.005);
  fitter.reset();
  fitter.restore(saved);
  const CircleFit b = fitter.fit({});
  EXPECT_EQ(a.centre_body_m, b.centre_body_m);
}

// Fit after every new point, as the tracker does: the warm start (the last fit as the first
// hypothesis, few samples) must give the cold fit's centre while the pipe stays put, and must not
// stick to the old centre when the pipe jumps (a new place: most points disagree with the last fit).
TEST(SweepCircleFit, WarmStartMatchesColdFitsAndFollowsAJump) {
  SweepCircleFitOptions warm_options;
  warm_options.window_points = 60;
  SweepCircleFitOptions cold_options = warm_options;
  cold_options.warm_start_inlier_fraction = 2.0;  // never warm
  SweepCircleFitter warm(warm_options), cold(cold_options);
  Lcg rng_warm{9}, rng_cold{9};
  const Eigen::Vector2d first(0.05, -0.03), second(-0.06, 0.04);
  fill(warm, first, 60, true, rng_warm);
  fill(cold, first, 60, true, rng_cold);
  for (int step = 0; step < 180; ++step) {
    const Eigen::Vector2d centre = step < 60 ? first : second;
    const double a = 2 * kPi * step / 60;
    add_point(warm, centre, a, step % 10 < 3, rng_warm);
    add_point(cold, centre, a, step % 10 < 3, rng_cold);
    const CircleFit w = warm.fit({}), c = cold.fit({});
    ASSERT_EQ(w.status, c.status) << "step " << step;
    if (step < 60 || step >= 120) {  // a consistent window: all old points, or all new ones
      EXPECT_NEAR((w.centre_body_m - c.centre_body_m).norm(), 0.0, 0.002) << "step " << step;
      EXPECT_NEAR((w.centre_body_m - centre).norm(), 0.0, 0.01) << "step " << step;
    }
  }
}

// The window radius (median over the 8 sectors of each sector's median distance) of an oval: four
// sectors lie nearer its major axis (~0.245 m) and four nearer its minor (~0.209 m); the mean of the
// two middle values reads its mean radius, the upper one alone would read the major axis.
TEST(SweepCircleFit, AnOvalsWindowRadiusIsItsMeanRadiusNotItsMajorAxis) {
  SweepCircleFitOptions o;
  o.window_points = 72;
  SweepCircleFitter fitter(o);
  const double a = 0.26, b = 0.20;  // horizontal major axis
  for (int i = 0; i < 72; ++i) {
    const double t = 2 * kPi * (i + 0.5) / 72;  // clock angle from up
    const double r = a * b / std::hypot(b * std::sin(t), a * std::cos(t));
    fitter.add(r * Eigen::Vector2d(std::sin(t), std::cos(t)), SectionPose{});
  }
  const CircleFit fit = fitter.fit(SectionPose{});
  EXPECT_NEAR(fit.median_distance_m, 0.227, 0.004);
}

TEST(SweepCircleFit, OptionsAreValidated) {
  SweepCircleFitOptions o;
  o.window_points = 500;
  EXPECT_EQ(validate(o).at(0), "SweepCircleFitOptions::window_points = 500: must be in [3, 128]");
  EXPECT_THROW(SweepCircleFitter{o}, std::invalid_argument);
  SweepCircleFitOptions warm;
  warm.warm_start_consensus_iterations = -1;
  EXPECT_EQ(validate(warm).at(0),
            "SweepCircleFitOptions::warm_start_consensus_iterations = -1: must be >= 0");
}

}  // namespace
}  // namespace pipescan::core
