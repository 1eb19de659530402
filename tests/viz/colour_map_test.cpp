#include "pipescan/viz/colour_map.h"

#include <gtest/gtest.h>

namespace pipescan::viz {
namespace {

TEST(ColourMap, NamesRoundTrip) {
  for (ColourMap m : {ColourMap::Ocean, ColourMap::Viridis, ColourMap::Gray, ColourMap::Diverging,
                      ColourMap::Thermal, ColourMap::Inferno}) {
    ColourMap back = ColourMap::Gray;
    ASSERT_TRUE(parse(to_string(m), back));
    EXPECT_EQ(back, m);
  }
  ColourMap m = ColourMap::Ocean;
  EXPECT_FALSE(parse("jet", m));
}

TEST(ColourMap, DivergingIsBlueWhiteRed) {
  const ColourTable& t = colour_table(ColourMap::Diverging);
  EXPECT_EQ(t[0], qRgb(0, 0, 255));
  EXPECT_EQ(t[255], qRgb(255, 0, 0));
  EXPECT_GE(qRed(t[127]), 253);
  EXPECT_GE(qGreen(t[128]), 253);
}

TEST(ColourMap, SonarMapsGetBrighterWithIntensity) {
  for (ColourMap m : kSonarColourMaps) {
    const ColourTable& t = colour_table(m);
    EXPECT_LT(qGray(t[0]), qGray(t[128])) << to_string(m);
    EXPECT_LT(qGray(t[128]), qGray(t[255])) << to_string(m);
  }
}

}  // namespace
}  // namespace pipescan::viz
