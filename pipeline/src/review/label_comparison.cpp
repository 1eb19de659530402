#include "pipescan/pipeline/review/label_comparison.h"

#include <cstdio>
#include <sstream>

#include "pipescan/io/labels/ground_truth.h"

namespace pipescan::pipeline {
namespace {

constexpr double kMm = 1e3;

std::map<std::size_t, std::optional<double>> ranges_of(const io::GroundTruth& truth) {
  std::map<std::size_t, std::optional<double>> out;
  for (const auto& [ping, t] : truth.pings) out[ping] = t.range_m;
  return out;
}

std::string mm(const std::optional<double>& v) {
  if (!v) return "none";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f mm", *v * kMm);
  return buffer;
}

nlohmann::json opt(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

}  // namespace

io::Result<LabelComparison> compare_labels(const std::filesystem::path& a, const std::filesystem::path& b,
                                           const std::string& log_name) {
  auto ta = io::read_ground_truth(a, log_name);
  if (!ta) return tl::unexpected(ta.error());
  auto tb = io::read_ground_truth(b, log_name);
  if (!tb) return tl::unexpected(tb.error());
  return LabelComparison{a, b, core::label_agreement(ranges_of(*ta), ranges_of(*tb))};
}

std::string comparison_text(const LabelComparison& c, std::size_t listed) {
  const core::LabelAgreement& g = c.agreement;
  std::ostringstream out;
  out << "labels A " << c.a.string() << "\nlabels B " << c.b.string() << "\n";
  out << "profiles labelled by both " << g.common << ", by A only " << g.only_a << ", by B only " << g.only_b
      << "\n";
  out << "wall/no wall: both wall " << g.both_wall << ", both none " << g.both_no_wall << ", A only "
      << g.a_wall_only << ", B only " << g.b_wall_only << "; agreement " << g.observed * 100.0
      << " %, Cohen's kappa "
      << (g.kappa ? std::to_string(*g.kappa) : std::string("undefined (one call only)")) << "\n";
  out << "range B - A where both saw a wall: RMSE " << mm(g.rmse_m) << ", mean " << mm(g.mean_difference_m)
      << ", largest " << mm(g.max_abs_difference_m) << "\n";
  out << "largest differences (ping_index: A, B):\n";
  for (std::size_t i = 0; i < g.differences.size() && i < listed; ++i) {
    const auto& d = g.differences[i];
    out << "  " << d.ping_index << ": " << mm(d.a_m) << ", " << mm(d.b_m) << "\n";
  }
  return out.str();
}

nlohmann::json comparison_json(const LabelComparison& c) {
  const core::LabelAgreement& g = c.agreement;
  nlohmann::json differences = nlohmann::json::array();
  for (const auto& d : g.differences)
    differences.push_back({{"ping_index", d.ping_index}, {"a_m", opt(d.a_m)}, {"b_m", opt(d.b_m)}});
  return {{"a", c.a.string()},
          {"b", c.b.string()},
          {"common", g.common},
          {"only_a", g.only_a},
          {"only_b", g.only_b},
          {"both_wall", g.both_wall},
          {"both_no_wall", g.both_no_wall},
          {"a_wall_only", g.a_wall_only},
          {"b_wall_only", g.b_wall_only},
          {"observed_agreement", g.observed},
          {"kappa", opt(g.kappa)},
          {"rmse_m", opt(g.rmse_m)},
          {"mean_difference_m", opt(g.mean_difference_m)},
          {"max_abs_difference_m", opt(g.max_abs_difference_m)},
          {"differences", differences}};
}

}  // namespace pipescan::pipeline
