// Station sources: constant speed, known length, odometer / truth tables; out-of-range times flagged.
#include "pipescan/core/inspect/station_source.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace pipescan::core {
namespace {

TEST(StationSource, ConstantSpeedCountsFromTheFirstPing) {
  const auto s = StationSource::constant_speed(0.25, 10.0, 1.0);
  EXPECT_EQ(s.name(), "constant_speed");
  EXPECT_NEAR(s.at(10.0).station_m, 1.0, 1e-12);
  EXPECT_NEAR(s.at(14.0).station_m, 2.0, 1e-12);
  EXPECT_TRUE(s.at(14.0).ok());
  const Station before = s.at(9.0);
  EXPECT_EQ(before.status, StationStatus::Extrapolated);
  EXPECT_NEAR(before.station_m, 0.75, 1e-12);
  EXPECT_NE(s.description().find("0.25 m/s"), std::string::npos);
}

TEST(StationSource, KnownLengthIsLinearBetweenEntryAndExitAndFlagsOutside) {
  const auto s = StationSource::known_length(40.0, 100.0, 300.0);
  EXPECT_EQ(s.name(), "known_length");
  EXPECT_NEAR(s.at(100.0).station_m, 0.0, 1e-12);
  EXPECT_NEAR(s.at(200.0).station_m, 20.0, 1e-12);
  EXPECT_NEAR(s.at(300.0).station_m, 40.0, 1e-12);
  EXPECT_TRUE(s.at(300.0).ok());
  EXPECT_EQ(s.at(301.0).status, StationStatus::Extrapolated);
  EXPECT_EQ(s.at(99.0).status, StationStatus::Extrapolated);
  EXPECT_THROW(StationSource::known_length(40.0, 300.0, 100.0), std::invalid_argument);
  EXPECT_THROW(StationSource::known_length(0.0, 0.0, 1.0), std::invalid_argument);
}

TEST(StationSource, OdometerInterpolatesAndHoldsTheEndsWithAFlag) {
  const auto s = StationSource::odometer({{0.0, 0.0}, {10.0, 2.0}, {20.0, 1.0}});  // reeled in after 10 s
  EXPECT_NEAR(s.at(5.0).station_m, 1.0, 1e-12);
  EXPECT_NEAR(s.at(15.0).station_m, 1.5, 1e-12);
  EXPECT_NEAR(s.at(10.0).station_m, 2.0, 1e-12);
  EXPECT_NEAR(s.at(20.0).station_m, 1.0, 1e-12);
  EXPECT_TRUE(s.at(20.0).ok());
  const Station after = s.at(25.0);
  EXPECT_EQ(after.status, StationStatus::OutsideTable);
  EXPECT_NEAR(after.station_m, 1.0, 1e-12);
  EXPECT_EQ(s.at(-1.0).status, StationStatus::OutsideTable);
}

TEST(StationSource, TablesMustIncreaseInTimeAndEmptyOnesGiveNoData) {
  EXPECT_THROW(StationSource::odometer({{0.0, 0.0}, {0.0, 1.0}}), std::invalid_argument);
  EXPECT_THROW(StationSource::truth({{1.0, 0.0}, {0.5, 1.0}}), std::invalid_argument);
  const auto empty = StationSource::truth({});
  EXPECT_EQ(empty.name(), "truth");
  EXPECT_EQ(empty.at(3.0).status, StationStatus::NoData);
}

TEST(StationSource, KindsRoundTripThroughTheirNames) {
  for (auto k : {StationSourceKind::ConstantSpeed, StationSourceKind::KnownLength, StationSourceKind::Odometer,
                 StationSourceKind::Truth}) {
    StationSourceKind parsed{};
    ASSERT_TRUE(parse(to_string(k), parsed));
    EXPECT_EQ(parsed, k);
  }
  StationSourceKind parsed{};
  EXPECT_FALSE(parse("payout", parsed));
}

}  // namespace
}  // namespace pipescan::core
