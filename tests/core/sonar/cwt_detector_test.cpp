// CwtDetector: scipy.signal.find_peaks_cwt semantics (fixture from scripts/compare_range_scipy.py)
// and synthetic echoes.
#include "pipescan/core/sonar/cwt_detector.h"

#include <gtest/gtest.h>

#include <iostream>
#include <sstream>

#include "synthetic_profiles.h"

namespace pipescan::core {
namespace {

using testing::data_path;
using testing::generate_profile;
using testing::make_profile;
using testing::read_lines;

TEST(CwtDetector, FirstRidgePeakMatchesScipyFindPeaksCwt) {
  const auto lines = read_lines(data_path("cwt_peaks.txt"));
  ASSERT_GE(lines.size(), 100u);
  CwtDetector detector;
  std::size_t agree = 0;
  std::size_t within_one = 0;
  std::size_t found = 0;
  for (const std::string& line : lines) {
    std::istringstream in(line);
    std::string kind, seed, n, peak;
    in >> kind >> seed >> n >> peak;
    const auto samples = generate_profile(kind, std::stoull(seed), std::stoul(n));
    const RangeDetection det = detector.detect(make_profile(samples));
    if (peak == "none") {
      agree += det.ok() ? 0 : 1;
      continue;
    }
    ++found;
    if (!det.ok()) {
      ADD_FAILURE() << line << ": no peak";
      continue;
    }
    const double k = *det.bin - 20.0 - 14.0;  // published mapping back to the edge index
    if (k == std::stod(peak)) ++agree;
    if (std::abs(k - std::stod(peak)) <= 1.0) ++within_one;
  }
  EXPECT_GT(found, 50u);
  std::cout << agree << " of " << lines.size() << " identical to scipy, " << within_one << " of " << found
            << " peaks within one bin\n";
  // The CWT runs in float (scipy in float64, via FFT): a near-tie between neighbouring coefficients
  // could resolve the other way, so allow two; every answer must be within a bin. (All 120 agree
  // with scipy 1.10 today.)
  EXPECT_EQ(within_one + (lines.size() - found), lines.size());
  EXPECT_GE(agree + 2, lines.size());
}

TEST(CwtDetector, FindsSyntheticEchoesWithinTwoBins) {
  CwtDetector detector;
  PaperDetector paper;
  std::size_t compared = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const auto samples = generate_profile("echo", seed, 666);
    const RangeDetection cwt = detector.detect(make_profile(samples));
    const RangeDetection ref = paper.detect(make_profile(samples));
    if (!ref.ok()) continue;
    ASSERT_TRUE(cwt.ok()) << seed;
    // Both detectors pick the same edge-response maximum up to the CWT's scale smoothing.
    if (std::abs(*cwt.bin - *ref.bin) <= 2.0) ++compared;
    EXPECT_GE(cwt.confidence, 0.0);
    EXPECT_LE(cwt.confidence, 1.0);
  }
  EXPECT_GT(compared, 150u);
}

TEST(CwtDetector, CleanStepIsFoundAtTheEdge) {
  std::vector<std::uint8_t> samples(666, 5);
  for (std::size_t i = 300; i < 330; ++i) samples[i] = 180;
  CwtDetector detector;
  const RangeDetection det = detector.detect(make_profile(samples), BinMapping::EdgeCentre);
  ASSERT_TRUE(det.ok());
  EXPECT_NEAR(*det.bin, 299.5, 2.0);
}

TEST(CwtDetector, BadAndEmptyProfiles) {
  CwtDetector detector;
  EXPECT_EQ(detector.detect(make_profile({})).fault, ProfileFault::NoSamples);
  EXPECT_EQ(detector.detect(make_profile(std::vector<std::uint8_t>(666, 0))).fault, ProfileFault::AllZeros);
  EXPECT_EQ(detector.detect(make_profile(std::vector<std::uint8_t>(666, 255))).fault,
            ProfileFault::AllSaturated);
  EXPECT_EQ(detector.detect(make_profile(std::vector<std::uint8_t>(30, 9))).fault, ProfileFault::TooShort);
  const RangeDetection flat = detector.detect(make_profile(std::vector<std::uint8_t>(666, 40)));
  EXPECT_EQ(flat.status, RangeStatus::NoReturn);
  EXPECT_FALSE(flat.range_m);
}

TEST(CwtDetector, NoAllocationPerProfileUpToCapacity) {
  CwtDetector detector({}, {}, 1300);
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    detector.detect(make_profile(generate_profile("echo", seed, seed % 2 ? 666 : 1200)));
  }
  EXPECT_EQ(detector.diagnostics().buffer_growths, 0u);
  detector.detect(make_profile(generate_profile("echo", 3, 2000)));
  EXPECT_EQ(detector.diagnostics().buffer_growths, 1u);
  EXPECT_EQ(detector.diagnostics().capacity_samples, 2000u);
}

TEST(CwtDetectorOptions, ValidateNamesTheField) {
  EXPECT_TRUE(validate(CwtDetectorOptions{}).empty());
  CwtDetectorOptions o;
  o.widths_bins = {4.0, 2.5};
  o.noise_percentile = 101.0;
  const auto errors = validate(o);
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_EQ(errors[0], "CwtDetectorOptions::widths_bins = 2.5: whole numbers in [1, 100]");
  EXPECT_EQ(errors[1], "CwtDetectorOptions::widths_bins = 2.5: strictly increasing");
  EXPECT_EQ(errors[2], "CwtDetectorOptions::noise_percentile = 101: in [0, 100]");
  EXPECT_THROW(CwtDetector{o}, std::invalid_argument);
}

}  // namespace
}  // namespace pipescan::core
