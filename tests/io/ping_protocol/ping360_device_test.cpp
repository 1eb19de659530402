// The Ping360's rules in one place: the head step the short way round, the firmware's and Ping
// Viewer's sweep orders (named apart), and the limits every config check uses.
#include "pipescan/io/ping_protocol/ping360_device.h"

#include <gtest/gtest.h>

#include <vector>

namespace pipescan::io::ping {
namespace {

std::vector<int> sweep(SweepRule rule, int start, int stop, int step, int n) {
  SweepState s;
  std::vector<int> out;
  for (int k = 0; k < n; ++k) out.push_back(next_sweep_angle_grad(rule, start, stop, step, s));
  return out;
}

TEST(Ping360Device, TheHeadStepIsTheShortWayRound) {
  EXPECT_EQ(head_step_grad(399, 0), 1);  // the wrap of a 1-grad turn: one gradian, not half a turn
  EXPECT_EQ(head_step_grad(390, 0), 10);
  EXPECT_EQ(head_step_grad(0, 250), 150);
  EXPECT_EQ(head_step_grad(5, 5), 0);
  EXPECT_EQ(signed_head_step_grad(399, 0), 1);
  EXPECT_EQ(signed_head_step_grad(0, 399), -1);
  EXPECT_EQ(signed_head_step_grad(0, 200), -200);  // [-200, 200)
  EXPECT_EQ(signed_head_step_grad(10, 20), 10);
}

TEST(Ping360Device, AFullTurnGoesRoundOneWayUnderBothRules) {
  for (const SweepRule rule : {SweepRule::Firmware, SweepRule::PingViewer}) {
    const auto a = sweep(rule, 0, 399, 10, 42);
    EXPECT_EQ(a[0], 0);
    EXPECT_EQ(a[39], 390);
    EXPECT_EQ(a[40], 0);
    EXPECT_EQ(a[41], 10);
    const auto b = sweep(rule, 0, 399, 30, 15);
    EXPECT_EQ(b[13], 390);
    EXPECT_EQ(b[14], 20);  // the offset moves on, as the firmware's head does
  }
}

TEST(Ping360Device, ASectorBouncesBetweenTheLastAnglesItReaches) {
  const std::vector<int> expected{150, 175, 200, 225, 250, 225, 200, 175, 150, 175};
  EXPECT_EQ(sweep(SweepRule::PingViewer, 150, 250, 25, 10), expected);
  EXPECT_EQ(sweep(SweepRule::Firmware, 150, 250, 25, 10), expected);
  const std::vector<int> uneven{100, 110, 120, 130, 140, 130};  // 145 is never reached at 10-grad steps
  EXPECT_EQ(sweep(SweepRule::Firmware, 100, 145, 10, 6), uneven);
}

TEST(Ping360Device, TheFirmwareGoesOneWayOnlyOverHalfATurn) {
  // 150 gradians (between a quarter and half a turn): back and forth, as the firmware's notes say.
  const auto narrow = sweep(SweepRule::Firmware, 100, 250, 10, 18);
  EXPECT_EQ(narrow[15], 250);
  EXPECT_EQ(narrow[16], 240);
  // 299 gradians: one way, wrapping to the sector's start.
  const auto wide = sweep(SweepRule::Firmware, 0, 299, 10, 32);
  EXPECT_EQ(wide[29], 290);
  EXPECT_EQ(wide[30], 0);
  // Ping Viewer sweeps anything short of the whole turn back and forth.
  const auto viewer = sweep(SweepRule::PingViewer, 0, 299, 10, 31);
  EXPECT_EQ(viewer[30], 280);
}

TEST(Ping360Device, TheLimitsAreTheDevicesOwn) {
  using L = Ping360Limits;
  EXPECT_EQ(L::kMinSamples, 200);
  EXPECT_EQ(L::kMaxSamples, 1200);
  EXPECT_EQ(L::kMinSamplePeriodTicks, 80);
  EXPECT_EQ(L::kMaxSamplePeriodTicks, 40000);
  EXPECT_EQ(L::kMaxTransmit_us, 1000);
  EXPECT_EQ(L::kMinFrequency_kHz, 500);
  EXPECT_EQ(L::kMaxFrequency_kHz, 1000);
  EXPECT_EQ(L::kMaxAngleGrad, 399);
}

}  // namespace
}  // namespace pipescan::io::ping
