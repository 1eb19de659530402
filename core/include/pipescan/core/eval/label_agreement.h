#pragma once
// How far two labelers agree on one log's profiles (ground truth for the range detectors): on the
// profiles both labelled, wall / no wall as Cohen's kappa, and where both saw a wall the range
// difference (b - a): RMSE, mean, largest. Labels are by ping index; nullopt = no wall. Deterministic.
#include <cstddef>
#include <map>
#include <optional>
#include <vector>

namespace pipescan::core {

struct LabelDifference {
  std::size_t ping_index = 0;
  std::optional<double> a_m, b_m;  // one without the other: a wall/no-wall disagreement
};

struct LabelAgreement {
  std::size_t common = 0, only_a = 0, only_b = 0;  // profiles labelled by both, by one
  std::size_t both_wall = 0, both_no_wall = 0, a_wall_only = 0, b_wall_only = 0;
  double observed = 0.0;        // fraction of common profiles with the same wall / no-wall call
  std::optional<double> kappa;  // (observed - chance) / (1 - chance); none when chance is 1
  std::optional<double> rmse_m, mean_difference_m, max_abs_difference_m;
  std::vector<LabelDifference> differences;  // every common profile, largest disagreement first
};

LabelAgreement label_agreement(const std::map<std::size_t, std::optional<double>>& a,
                               const std::map<std::size_t, std::optional<double>>& b);

}  // namespace pipescan::core
