// The live module's traversal goal over many seeds of the closed-loop world (a 20 m pipe with
// deformations, a bend and a 0.2 m/s current): every seed reaches the end with a centring RMSE within
// 2 cm. PIPESCAN_LIVE_SEEDS seeds (10 in CI; the documented suite runs 50); it writes live_seeds.csv
// (one row a seed), live_error_along_pipe.csv and .png (the error's RMS and worst by metre of pipe) into
// the working folder, and live_contacts.csv: every contact step, its hull point and the attitude.
// Wall contact is counted and written, not held to zero (docs/live.md says why).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "headless_gui.h"
#include "live_rig.h"
#include "pipescan/viz/plot.h"
#include "pipescan/viz/png_file.h"

namespace pipescan::pipeline {
namespace {

// The error counts from kSettle_s: the arm (0.5 s after the start) and the estimate's first turns.
constexpr double kSettle_s = 5.0, kLength_m = 20.0, kLimit_s = 200.0;
constexpr int kDefaultSeeds = 10;
constexpr std::size_t kBins = 20;  // one a metre

struct SeedResult {
  int seed = 0;
  double time_s = 0.0, distance_m = 0.0, rmse_m = 0.0, max_m = 0.0;
  double rmse_x_m = 0.0, rmse_z_m = 0.0;  // lateral and vertical parts
  std::size_t contacts = 0;
  std::vector<std::string> contact_rows;  // one a contact step: where, which hull point, the attitude
  std::vector<double> bin_sum_sq = std::vector<double>(kBins, 0.0), bin_max = std::vector<double>(kBins, 0.0);
  std::vector<std::size_t> bin_n = std::vector<std::size_t>(kBins, 0);
};

// The contacts since `seen`: station, the hull point (body x starboard, y forward, z up), the yaw
// off the pipe axis, pitch, roll and the true centre offset.
void record_contacts(const std::vector<sim::Contact>& contacts, std::size_t& seen, const sim::PipeModel& pipe,
                     const sim::VehiclePose& pose, const Eigen::Vector2d& offset,
                     std::vector<std::string>& rows) {
  constexpr double kStep_m = 0.05;
  for (; seen < contacts.size(); ++seen) {
    const sim::Contact& c = contacts[seen];
    const Eigen::Vector3d body = pose.body_to_world().transpose() * (c.point_pipe_m - pose.position_world_m);
    const double s = pose.position_world_m.y();
    const Eigen::Vector2d slope =
        (pipe.centreline_m(s + kStep_m) - pipe.centreline_m(s - kStep_m)) / (2 * kStep_m);
    const Eigen::Vector3d forward = pose.body_to_world() * Eigen::Vector3d::UnitY();
    const double yaw_off = std::atan2(forward.x(), forward.y()) - std::atan(slope.x());
    char row[256];
    std::snprintf(row, sizeof row, "%.3f,%.3f,%.1f,%.0f,%.0f,%.0f,%.2f,%.2f,%.2f,%.1f,%.1f", c.t_s,
                  c.station_m, 1000 * c.penetration_m, 1000 * body.x(), 1000 * body.y(), 1000 * body.z(),
                  yaw_off * 180 / M_PI, pose.pitch_rad * 180 / M_PI, pose.roll_rad * 180 / M_PI,
                  1000 * offset.x(), 1000 * offset.y());
    rows.emplace_back(row);
  }
}

SeedResult traverse(int seed) {
  test::Rig rig(test::world("deformed_bend_flow.toml", seed), [](LiveOptions& o) {
    o.supervisor.wall_clearance_m = 0.0;  // no operator to resume: contacts are counted instead
  });
  SeedResult r;
  r.seed = seed;
  std::size_t seen = 0;
  while (rig.distance() < kLength_m && rig.t < kLimit_s) {
    if (!rig.step(kSettle_s)) {
      seen = rig.emu->world().contacts().size();
      continue;
    }
    record_contacts(rig.emu->world().contacts(), seen, rig.emu->pipe(), rig.emu->world().pose(), rig.offset,
                    r.contact_rows);
    const double e = rig.offset.norm();
    const double along = std::clamp(rig.distance(), 0.0, kLength_m - 1e-9);
    const auto bin = static_cast<std::size_t>(along / kLength_m * kBins);
    r.bin_sum_sq[bin] += e * e;
    r.bin_max[bin] = std::max(r.bin_max[bin], e);
    ++r.bin_n[bin];
  }
  r.time_s = rig.t;
  r.distance_m = rig.distance();
  r.rmse_m = rig.rmse();
  r.rmse_x_m = rig.rmse_x();
  r.rmse_z_m = rig.rmse_z();
  r.max_m = rig.max_error;
  r.contacts = rig.contacts();
  return r;
}

void write_along_pipe(const std::vector<SeedResult>& results) {
  std::ofstream csv("live_error_along_pipe.csv");
  csv << "station_from_m,station_to_m,rms_error_mm,max_error_mm\n";
  viz::PlotOptions po;
  po.title = "pipescan-live against the emulator: centring error along the pipe, " +
             std::to_string(results.size()) + " seeds";
  po.x_label = "distance along the pipe (m)";
  po.y_label = "true centring error (mm)";
  viz::Plot plot(po);
  viz::PlotSeries rms{"RMS over the seeds", {}, {}, QColor(31, 119, 180)},
      worst{"worst", {}, {}, QColor(214, 39, 40)};
  for (std::size_t b = 0; b < kBins; ++b) {
    double s = 0.0, mx = 0.0;
    std::size_t n = 0;
    for (const auto& r : results) s += r.bin_sum_sq[b], n += r.bin_n[b], mx = std::max(mx, r.bin_max[b]);
    const double from = kLength_m * static_cast<double>(b) / kBins, to = from + kLength_m / kBins;
    const double rms_mm = n ? 1000.0 * std::sqrt(s / static_cast<double>(n)) : NAN;
    const double max_mm = n ? 1000.0 * mx : NAN;
    csv << from << ',' << to << ',' << rms_mm << ',' << max_mm << '\n';
    for (auto* series : {&rms, &worst}) series->x.push_back(0.5 * (from + to));
    rms.y.push_back(rms_mm);
    worst.y.push_back(max_mm);
  }
  plot.add_series(rms);
  plot.add_series(worst);
  plot.add_hline(20.0, QColor(120, 120, 120), "goal: RMSE 20 mm");
  EXPECT_TRUE(viz::write_png(plot.render(), "live_error_along_pipe.png"));
}

TEST(LiveSeeds, EverySeedReachesTheEndCentredWithin2cm) {
  test::ensure_headless_gui();
  const char* env = std::getenv("PIPESCAN_LIVE_SEEDS");
  const int seeds = env ? std::max(1, std::atoi(env)) : kDefaultSeeds;
  std::vector<SeedResult> results;
  std::ofstream csv("live_seeds.csv");
  csv << "seed,time_s,distance_m,rmse_mm,rmse_x_mm,rmse_z_mm,max_error_mm,contact_steps\n";
  for (int seed = 1; seed <= seeds; ++seed) {
    results.push_back(traverse(seed));
    const SeedResult& r = results.back();
    csv << r.seed << ',' << r.time_s << ',' << r.distance_m << ',' << 1000 * r.rmse_m << ','
        << 1000 * r.rmse_x_m << ',' << 1000 * r.rmse_z_m << ',' << 1000 * r.max_m << ',' << r.contacts
        << '\n';
    EXPECT_GE(r.distance_m, kLength_m) << "seed " << seed;
    EXPECT_LE(r.rmse_m, 0.02) << "seed " << seed;
  }
  write_along_pipe(results);
  std::ofstream contacts_csv("live_contacts.csv");
  contacts_csv
      << "seed,t_s,station_m,penetration_mm,hull_x_mm,hull_y_mm,hull_z_mm,yaw_off_axis_deg,pitch_deg,"
         "roll_deg,centre_x_mm,centre_z_mm\n";
  for (const auto& r : results)
    for (const auto& row : r.contact_rows) contacts_csv << r.seed << ',' << row << '\n';
  std::size_t touched = 0;
  for (const auto& r : results) touched += r.contacts > 0 ? 1 : 0;
  std::printf("%d seeds: %zu touched the wall\n", seeds, touched);
}

}  // namespace
}  // namespace pipescan::pipeline
