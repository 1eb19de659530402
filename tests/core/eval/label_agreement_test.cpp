// Agreement between two labelers: Cohen's kappa against a hand-worked table, the range differences
// where both saw a wall, the profiles only one labelled, the largest disagreement listed first.
#include "pipescan/core/eval/label_agreement.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pipescan::core {
namespace {

using Labels = std::map<std::size_t, std::optional<double>>;

TEST(LabelAgreement, KappaAndRangeDifferencesMatchAHandWorkedCase) {
  // 10 common profiles: 6 both wall, 2 both none, 1 wall only for a, 1 only for b.
  Labels a, b;
  for (std::size_t i = 0; i < 6; ++i) {
    a[i] = 0.20;
    b[i] = 0.20 + (i % 2 ? 0.004 : -0.002);
  }
  a[6] = b[6] = std::nullopt;
  a[7] = b[7] = std::nullopt;
  a[8] = 0.3;
  b[8] = std::nullopt;
  a[9] = std::nullopt;
  b[9] = 0.25;
  a[20] = 0.2;  // a only
  b[30] = 0.2;  // b only
  b[31] = std::nullopt;
  const LabelAgreement g = label_agreement(a, b);
  EXPECT_EQ(g.common, 10U);
  EXPECT_EQ(g.only_a, 1U);
  EXPECT_EQ(g.only_b, 2U);
  EXPECT_EQ(g.both_wall, 6U);
  EXPECT_EQ(g.both_no_wall, 2U);
  EXPECT_EQ(g.a_wall_only, 1U);
  EXPECT_EQ(g.b_wall_only, 1U);
  EXPECT_DOUBLE_EQ(g.observed, 0.8);
  // p_a = p_b = 0.7: chance = 0.49 + 0.09 = 0.58; kappa = (0.8 - 0.58) / 0.42.
  ASSERT_TRUE(g.kappa);
  EXPECT_NEAR(*g.kappa, 0.22 / 0.42, 1e-12);
  EXPECT_NEAR(*g.rmse_m, std::sqrt((3 * 16e-6 + 3 * 4e-6) / 6), 1e-12);
  EXPECT_NEAR(*g.mean_difference_m, 0.001, 1e-12);
  EXPECT_NEAR(*g.max_abs_difference_m, 0.004, 1e-12);
  ASSERT_EQ(g.differences.size(), 10U);
  EXPECT_NE(g.differences[0].a_m.has_value(), g.differences[0].b_m.has_value());  // wall vs none first
  EXPECT_NE(g.differences[1].a_m.has_value(), g.differences[1].b_m.has_value());
  EXPECT_NEAR(*g.differences[2].b_m - *g.differences[2].a_m, 0.004, 1e-12);
}

TEST(LabelAgreement, IdenticalLabelsAgreeFullyAndDisjointOnesNotAtAll) {
  Labels a{{1, 0.2}, {2, std::nullopt}, {3, 0.3}};
  const LabelAgreement same = label_agreement(a, a);
  EXPECT_DOUBLE_EQ(same.observed, 1.0);
  EXPECT_DOUBLE_EQ(*same.kappa, 1.0);
  EXPECT_DOUBLE_EQ(*same.rmse_m, 0.0);
  const LabelAgreement none = label_agreement(a, Labels{{7, 0.2}});
  EXPECT_EQ(none.common, 0U);
  EXPECT_FALSE(none.kappa);
  EXPECT_FALSE(none.rmse_m);
  // Every profile a wall for both: chance agreement is 1, kappa undefined.
  EXPECT_FALSE(label_agreement(Labels{{1, 0.2}}, Labels{{1, 0.21}}).kappa);
}

}  // namespace
}  // namespace pipescan::core
