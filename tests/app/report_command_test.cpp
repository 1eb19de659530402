// pipescan inspect and report run as processes on a bundled simulated session: the outputs' content
// (PDF text and pages, PNG sizes and pixels, PLY read back with PCL, JSON fields), the batch index,
// skipping up-to-date inputs, shards, and a failing input that does not stop the others.
#include <gtest/gtest.h>

#include <QColor>
#include <QImage>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "pipescan/io/labels/csv_line.h"
#include "pipescan/io/ply/wall_ply.h"
#include "pipescan_process.h"

namespace {

namespace fs = std::filesystem;
const fs::path kSim = fs::path(PIPESCAN_SOURCE_DIR) / "datasets" / "sim";

std::string run(const std::string& command, int* status) {
  std::string out;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  std::array<char, 4096> buffer{};
  while (std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) out.append(buffer.data(), n);
  *status = pclose(pipe);
  return out;
}

using pipescan::test::fresh_dir;
using pipescan::test::read_whole;

fs::path fresh(const std::string& name) { return fresh_dir(name); }

// In one pixel column: is there a light blue pixel above and one below the dark blue series line?
std::pair<bool, bool> band_around_line(const QImage& image, int x) {
  auto near = [](QColor c, QColor to, int tolerance) {
    return std::abs(c.red() - to.red()) + std::abs(c.green() - to.green()) + std::abs(c.blue() - to.blue()) <
           tolerance;
  };
  const QColor dark(31, 119, 180);
  std::vector<int> line, light;
  for (int y = 0; y < image.height(); ++y) {
    const QColor c = image.pixelColor(x, y);
    if (near(c, dark, 40))
      line.push_back(y);
    else if (c.blue() > 200 && c.red() > 60 && c.red() < 200 && c.green() > c.red() && c.blue() > c.green())
      light.push_back(y);
  }
  if (line.empty()) return {false, false};
  const int y_line = line[line.size() / 2];
  bool above = false, below = false;
  for (const int y : light) {
    above |= y < y_line - 3;
    below |= y > y_line + 3;
  }
  return {above, below};
}

TEST(ReportCommand, OneSessionGivesAPdfFiguresPlyAndJsonWithTheRightContent) {
  const auto out = fresh("pipescan_report_one");
  int status = 0;
  const std::string log = run(std::string(PIPESCAN_EXE) + " report " +
                                  (kSim / "dent_and_constriction").string() + " --out " + out.string(),
                              &status);
  ASSERT_EQ(status, 0) << log;
  const auto dir = out / "dent_and_constriction";
  // PDF: pages and text.
  const std::string text = run("pdftotext -layout " + (dir / "report.pdf").string() + " -", &status);
  ASSERT_EQ(status, 0);
  EXPECT_NE(text.find("Pipe inspection report"), std::string::npos);
  EXPECT_NE(text.find("Summary"), std::string::npos);
  EXPECT_NE(text.find("base diameter"), std::string::npos);
  EXPECT_NE(text.find("Figure 1:"), std::string::npos);
  // The simulator's session names its true stations: measured, not assumed.
  EXPECT_NE(text.find("ground truth"), std::string::npos);
  EXPECT_EQ(text.find("ASSUMED"), std::string::npos);
  EXPECT_EQ(text.find("m (assumed stations)"), std::string::npos);
  const std::string info = run("pdfinfo " + (dir / "report.pdf").string(), &status);
  const int pages = std::stoi(info.substr(info.find("Pages:") + 6));
  EXPECT_GE(pages, 4);
  // The defect table rows are in the PDF: every defect's code appears.
  const auto defects = nlohmann::json::parse(read_whole(dir / "defects.json"));
  ASSERT_TRUE(defects.is_array());
  for (const auto& d : defects) {
    EXPECT_NE(text.find(d["code"].get<std::string>()), std::string::npos);
    for (const char* key : {"type", "code", "start_m", "end_m", "max_value", "clock", "severity", "status",
                            "max_value_sd", "start_sd_m", "end_sd_m", "clock_sd_h", "margin_sigmas"}) {
      EXPECT_TRUE(d.contains(key)) << key;
    }
    // Each figure with its standard uncertainty, in the files and in the PDF's table.
    EXPECT_GT(d["max_value_sd"].get<double>(), 0.0);
    EXPECT_LT(d["max_value_sd"].get<double>(), 0.5 * d["max_value"].get<double>());
    const std::string value = QString::number(d["max_value"].get<double>(), 'f', 1).toStdString() + " ± " +
                              QString::number(d["max_value_sd"].get<double>(), 'f', 1).toStdString();
    EXPECT_NE(text.find(value), std::string::npos) << value;
  }
  EXPECT_NE(text.find("largest value ± 1 sd"), std::string::npos);
  // summary.json: the schema's fields and the same defects.
  const auto summary = nlohmann::json::parse(read_whole(dir / "summary.json"));
  for (const char* key :
       {"length_m", "base_diameter_m", "worst_ovality_pct", "worst_area_loss_pct", "defects"}) {
    EXPECT_TRUE(summary.contains(key)) << key;
  }
  EXPECT_EQ(summary["defects"], defects);
  EXPECT_EQ(summary["defects_flagged"].get<std::size_t>() + summary["defects_possible"].get<std::size_t>(),
            defects.size());
  EXPECT_GT(summary["base_diameter_sd_m"].get<double>(), 0.0);  // the clean sections' mean
  EXPECT_LT(summary["base_diameter_sd_m"].get<double>(), 0.005);
  EXPECT_GT(summary["worst_area_loss_sd_pct"].get<double>(), 0.0);
  EXPECT_NEAR(summary["base_diameter_m"].get<double>(), 0.46, 0.46 * 0.02);
  EXPECT_GT(summary["length_m"].get<double>(), 5.0);
  // The constriction of this case (8.0-9.5 m of pipe; the traversal starts at 1.0 m, constant speed from
  // 0) shows as area loss beyond the 5 % band near its end.
  EXPECT_GT(summary["worst_area_loss_pct"].get<double>(), 8.0);
  // Both dents and the ring are found (the case is slow enough for the helix to cross each dent).
  EXPECT_EQ(summary["defects_by_type"].value("deformation_inward_bulge", 0), 2);
  EXPECT_EQ(summary["defects_by_type"].value("constriction", 0), 1);
  // The scan's resolution: 10-gradian steps, a turn in 2.67 s at the default 0.25 m/s stations.
  // What the estimate used: the session's tlog gives depth, attitude and the IMU at (nearly) every ping,
  // and its depth the wander period.
  const auto& estimate = summary["estimate"];
  const auto pings = summary["pings"].get<std::size_t>();
  EXPECT_EQ(estimate["pings_with_depth"].get<std::size_t>(), pings);
  EXPECT_GE(estimate["pings_with_imu"].get<std::size_t>() + 2, pings);
  EXPECT_TRUE(estimate["imu_used"].get<bool>());
  EXPECT_EQ(estimate["wander_period_from"], "depth");
  EXPECT_GT(estimate["wander_period_s"].get<double>(), 1.5);
  EXPECT_LT(estimate["wander_period_s"].get<double>(), 30.0);
  EXPECT_NE(text.find("wander period"), std::string::npos);
  EXPECT_NEAR(summary["resolution"]["angular_step_deg"].get<double>(), 9.0, 1e-9);
  // 0.15 m/s over a 39-ping turn at 15 Hz.
  EXPECT_NEAR(summary["resolution"]["helix_pitch_m"].get<double>(), 0.15 * 39.0 / 15.0, 0.02);
  EXPECT_NE(text.find("Scan resolution: one head turn covers 0.39 m"), std::string::npos);
  // PNGs: sizes, and the polar image of a round pipe puts the detected wall points (red) on a ring at
  // the wall's pixel radius: 640 px image, 2.5 r range at the edge -> r at 320 / 2.5 = 128 px.
  const QImage waterfall(QString::fromStdString((dir / "waterfall.png").string()));
  EXPECT_EQ(waterfall.size(), QSize(800, 450));
  const QImage fan(QString::fromStdString((dir / "fan_1.png").string()));
  ASSERT_EQ(fan.size(), QSize(640, 640));
  int red = 0, red_on_ring = 0;
  for (int y = 0; y < fan.height(); ++y) {
    for (int x = 0; x < fan.width(); ++x) {
      if (fan.pixelColor(x, y) != QColor(255, 60, 60)) continue;
      ++red;
      red_on_ring += std::abs(std::hypot(x - 320.0, y - 320.0) - 128.0) < 20.0;
    }
  }
  EXPECT_GT(red, 100);
  EXPECT_GT(red_on_ring, red * 9 / 10);
  // The area-loss chart shades its threshold band (5 %) in light red above the line's level.
  const QImage area(QString::fromStdString((dir / "area_loss.png").string()));
  EXPECT_EQ(area.size(), QSize(800, 450));
  // The mean-diameter chart draws its 2-sigma band: light blue lines above and below the dark line.
  const QImage d_mean(QString::fromStdString((dir / "d_mean.png").string()));
  ASSERT_EQ(d_mean.size(), QSize(800, 450));
  const auto [above, below] = band_around_line(d_mean, d_mean.width() / 2);
  EXPECT_TRUE(above && below) << "2-sigma band lines above " << above << ", below " << below;
  // PLY: read back with PCL; one point per ping with a wall point in the pipe frame.
  auto cloud = pipescan::io::read_wall_cloud(dir / "cloud.ply");
  ASSERT_TRUE(cloud);
  EXPECT_GT(cloud->size(), 300u);
  double mean_radius = 0;
  for (const auto& p : *cloud) mean_radius += std::hypot(p.x_m, p.z_m);
  EXPECT_NEAR(mean_radius / static_cast<double>(cloud->size()), 0.23, 0.02);
  EXPECT_NE(read_whole(dir / "mesh.ply").find("element face"), std::string::npos);
  // sections.csv: the documented columns.
  const std::string sections = read_whole(dir / "sections.csv");
  for (const char* column : {"station_m", "d_mean_m", "d_min_m", "d_max_m", "ovality_pct", "area_loss_pct",
                             "reliable", "d_mean_sd_m", "ovality_sd_pct", "area_loss_sd_pct"}) {
    EXPECT_NE(sections.find(column), std::string::npos) << column;
  }
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Logs without a session file, a station table or an odometer: a constant speed's stations, stated as
// an assumption in the PDF, its notes and its length.
TEST(ReportCommand, AssumedStationsAreSaidToBeAssumed) {
  const auto in = fresh("pipescan_report_bare_in"), out = fresh("pipescan_report_bare");
  fs::create_directories(in);
  for (const char* f : {"ping360.bin", "ping1d.bin", "telemetry.tlog"})
    fs::copy_file(kSim / "straight_clean" / f, in / f);
  int status = 0;
  const std::string log = run(
      std::string(PIPESCAN_EXE) + " report " + in.string() + " --radius 0.23 --out " + out.string(), &status);
  ASSERT_EQ(status, 0) << log;
  const auto pdf = out / in.filename() / "report.pdf";
  const std::string text = run("pdftotext -layout " + pdf.string() + " -", &status);
  ASSERT_EQ(status, 0);
  EXPECT_NE(text.find("ASSUMED, not measured: constant_speed"), std::string::npos);
  EXPECT_NE(text.find("stations assumed: constant_speed"), std::string::npos) << "in the notes";
  EXPECT_NE(text.find("m (assumed stations)"), std::string::npos);
}

// A silted culvert: one settled deposit with its height and volume, no wall flag, and its figures.
TEST(ReportCommand, ASiltedCulvertIsReportedAsOneDeposit) {
  const auto out = fresh("pipescan_report_silt");
  int status = 0;
  const std::string log = run(
      std::string(PIPESCAN_EXE) + " report " + (kSim / "silted_culvert").string() + " --out " + out.string(),
      &status);
  ASSERT_EQ(status, 0) << log;
  const auto dir = out / "silted_culvert";
  const auto defects = nlohmann::json::parse(read_whole(dir / "defects.json"));
  ASSERT_EQ(defects.size(), 1u) << defects.dump(1);
  const auto& d = defects[0];
  EXPECT_EQ(d["type"], "deposit_settled");
  EXPECT_EQ(d["code"], "DSZ");
  EXPECT_NEAR(d["height_pct"].get<double>(), 15.0, 3.0);  // 9 cm of 0.60 m
  // The truth: a circular segment 9 cm high over 5.5 m plus its two 0.5 m ramps (0.1446 m^3).
  EXPECT_NEAR(d["volume_m3"].get<double>(), 0.1446, 0.2 * 0.1446);
  EXPECT_GT(d["volume_sd_m3"].get<double>(), 0.0);
  const auto summary = nlohmann::json::parse(read_whole(dir / "summary.json"));
  EXPECT_EQ(summary["deposits"]["count"], 1);
  EXPECT_GT(summary["worst_capacity_loss_pct"].get<double>(), 5.0);
  const std::string text = run("pdftotext -layout " + (dir / "report.pdf").string() + " -", &status);
  EXPECT_NE(text.find("settled deposits"), std::string::npos);
  EXPECT_NE(text.find("DSZ"), std::string::npos);
  EXPECT_NE(text.find("ASTM F1216"), std::string::npos);
  EXPECT_NE(text.find("ISO 3162"), std::string::npos);
  // The deposit figure: its line (dark blue) rises above the threshold band in the deposit's stretch.
  const QImage deposit(QString::fromStdString((dir / "deposit.png").string()));
  ASSERT_FALSE(deposit.isNull());
  int line_pixels = 0;
  for (int y = 0; y < deposit.height(); ++y)
    for (int x = 0; x < deposit.width(); ++x) {
      const QColor c = deposit.pixelColor(x, y);
      line_pixels += std::abs(c.red() - 31) + std::abs(c.green() - 119) + std::abs(c.blue() - 180) < 40;
    }
  EXPECT_GT(line_pixels, 200);
  EXPECT_FALSE(QImage(QString::fromStdString((dir / "capacity.png").string())).isNull());
  // The 3D picture: the pipe's surface covers a good part of it (not the background), and its
  // title states the along-pipe compression.
  const QImage pipe(QString::fromStdString((dir / "pipe_3d.png").string()));
  ASSERT_FALSE(pipe.isNull());
  int surface = 0;
  for (int y = 0; y < pipe.height(); ++y)
    for (int x = 0; x < pipe.width(); ++x) surface += QColor(pipe.pixel(x, y)) != QColor(24, 24, 32);
  EXPECT_GT(surface, pipe.width() * pipe.height() / 10);
  EXPECT_NE(text.find("distance drawn at 1:"), std::string::npos);  // the caption states the compression
}

TEST(ReportCommand, BatchIndexSkipsUpToDateInputsAndShardsSplitTheWork) {
  const auto out = fresh("pipescan_report_batch");
  int status = 0;
  const std::string exe = PIPESCAN_EXE;
  run(exe + " report " + kSim.string() + " --out " + out.string() + " -j 2", &status);
  ASSERT_EQ(status, 0);
  const std::string index = read_whole(out / "index.csv");
  EXPECT_EQ(std::count(index.begin(), index.end(), '\n'), 7);  // header + the 6 bundled cases
  EXPECT_NE(read_whole(out / "index.html").find("<a href=\"straight_clean/report.pdf\">"), std::string::npos);
  // Again: nothing to do.
  run(exe + " report " + kSim.string() + " --out " + out.string(), &status);
  ASSERT_EQ(status, 0);
  const std::string skipped = read_whole(out / "index.csv");
  EXPECT_EQ(count_of(skipped, "skipped (up to date)"), 6u) << skipped;
  // A skipped row keeps its summary columns: the same length and worst defect as when it was made.
  auto row_of = [](const std::string& csv, const std::string& id) {
    std::istringstream lines(csv);
    for (std::string line; std::getline(lines, line);)
      if (line.rfind(id + ",", 0) == 0) return pipescan::io::split_csv_line(line);
    return std::vector<std::string>{};
  };
  const auto made = row_of(index, "dent_and_constriction"), kept = row_of(skipped, "dent_and_constriction");
  ASSERT_EQ(made.size(), 7u);
  ASSERT_EQ(kept.size(), 7u);
  EXPECT_FALSE(kept[4].empty());
  EXPECT_EQ(kept[4].substr(0, 5), made[4].substr(0, 5));  // length_m
  EXPECT_EQ(kept[5], made[5]);                            // worst_defect
  EXPECT_NE(made[5], "");
  // Any option outside the config changes the stamp: the inspection is redone, not skipped.
  for (const char* option :
       {" --ping360-zero 3", " --speed-of-sound 1480", " --ping1d-offset 0.1,0,0", " --speed 0.3"}) {
    run(exe + " report " + (kSim / "straight_clean").string() + " --out " + out.string() + option, &status);
    ASSERT_EQ(status, 0) << option;
    EXPECT_EQ(count_of(read_whole(out / "index.csv"), ",ok,"), 1u) << option;
  }
  // Shards 1/2 and 2/2 together cover the batch once.
  const auto a = fresh("pipescan_report_shard_a"), b = fresh("pipescan_report_shard_b");
  run(exe + " report " + kSim.string() + " --out " + a.string() + " --shard 1/2", &status);
  ASSERT_EQ(status, 0);
  run(exe + " report " + kSim.string() + " --out " + b.string() + " --shard 2/2", &status);
  ASSERT_EQ(status, 0);
  const std::string ia = read_whole(a / "index.csv"), ib = read_whole(b / "index.csv");
  EXPECT_EQ(std::count(ia.begin(), ia.end(), '\n') + std::count(ib.begin(), ib.end(), '\n'), 8);
  // pipescan index joins the shards' indexes into one, linking each report from the joined folder.
  const auto joined = fresh("pipescan_report_shard_joined");
  run(exe + " index " + joined.string() + " " + a.string() + " " + b.string(), &status);
  ASSERT_EQ(status, 0);
  const std::string ij = read_whole(joined / "index.csv");
  EXPECT_EQ(std::count(ij.begin(), ij.end(), '\n'), 7) << ij;
  EXPECT_NE(ij.find("../pipescan_report_shard_a/"), std::string::npos) << ij;
  EXPECT_NE(ij.find("../pipescan_report_shard_b/"), std::string::npos) << ij;
  EXPECT_NE(read_whole(joined / "index.html").find("report.pdf</a>"), std::string::npos);
}

TEST(ReportCommand, AFailingInputIsReportedAndDoesNotStopTheOthers) {
  const auto in = fresh("pipescan_report_failing_in");
  fs::create_directories(in / "good");
  fs::create_directories(in / "bad");
  for (const char* f : {"ping360.bin", "ping1d.bin"})
    fs::copy_file(kSim / "straight_clean" / f, in / "good" / f);
  // A session whose description points at a Ping360 log that is not a log.
  std::ofstream(in / "bad" / "ping360.bin") << "this is not a sonar log";
  std::ofstream(in / "bad" / "session.toml")
      << "[session]\nformat_version = 1\n[session.files]\nping360 = \"ping360.bin\"\n";
  const auto out = fresh("pipescan_report_failing_out");
  int status = 0;
  const std::string log =
      run(std::string(PIPESCAN_EXE) + " report " + in.string() + " --out " + out.string(), &status);
  EXPECT_NE(status, 0) << log;
  const std::string index = read_whole(out / "index.csv");
  EXPECT_NE(index.find("good,"), std::string::npos);
  EXPECT_NE(index.find(",ok,"), std::string::npos);
  EXPECT_NE(index.find("bad,"), std::string::npos);
  EXPECT_NE(index.find(",failed,"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "good" / "report.pdf"));
}

TEST(InspectCommand, WritesTheInspectionFilesWithTheStationSourceNamed) {
  const auto out = fresh("pipescan_inspect_truth");
  int status = 0;
  const auto dir = kSim / "dent_and_constriction";
  const std::string log =
      run(std::string(PIPESCAN_EXE) + " inspect " + dir.string() + " --station truth --station-table " +
              (dir / "truth_pings.csv").string() + " --out " + out.string() + " --ply-ascii",
          &status);
  ASSERT_EQ(status, 0) << log;
  for (const char* f :
       {"sections.csv", "defects.csv", "defects.json", "summary.json", "cloud.ply", "mesh.ply"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  EXPECT_NE(read_whole(out / "sections.csv").find("station source: truth"), std::string::npos);
  EXPECT_EQ(log.find("stations assumed"), std::string::npos) << "measured stations are no assumption";
  EXPECT_NE(read_whole(out / "cloud.ply").find("format ascii 1.0"), std::string::npos);
  // With the true stations, the 15 % constriction (8.0-9.5 m) is flagged inside its interval.
  const auto defects = nlohmann::json::parse(read_whole(out / "defects.json"));
  bool constriction = false;
  for (const auto& d : defects) {
    if (d["code"] == "MSC") {
      constriction = true;
      EXPECT_GT(d["end_m"].get<double>(), 8.0);
      EXPECT_LT(d["start_m"].get<double>(), 9.5);
    }
  }
  EXPECT_TRUE(constriction) << defects.dump(2);
}

// inspect and report read the tracker's [track...] tables from --config: a bad value is refused up
// front naming its field, an unknown key or table names its line, and a valid table changes the result (here
// the tracker refitting every ping instead of every second one moves the sections' centres).
TEST(InspectCommand, ReadsTheTrackerTablesOfTheConfig) {
  const auto dir = kSim / "dent_and_constriction";
  const auto out = fresh("pipescan_inspect_config");
  fs::create_directories(out);
  const std::string exe = std::string(PIPESCAN_EXE) + " inspect " + dir.string() + " --out ";
  int status = 0;
  const auto bad_value = out / "bad_value.toml", bad_key = out / "bad_key.toml", good = out / "good.toml";
  std::ofstream(bad_value) << "[track.estimator]\nfit_every_updates = 0\n";
  std::ofstream(bad_key) << "[track.circle_fit]\nwindow_pointz = 40\n";
  // The sections stand on the tracker's centre only with the offline smoother off.
  const auto causal = out / "causal.toml";
  std::ofstream(causal) << "[inspect.centre_smoothing]\nlag_rad = 0\n";
  std::ofstream(good)
      << "[track.estimator]\nfit_every_updates = 1\n[inspect.centre_smoothing]\nlag_rad = 0\n";
  std::string log = run(exe + (out / "a").string() + " --config " + bad_value.string(), &status);
  EXPECT_NE(status, 0);
  EXPECT_NE(log.find("CentreEstimatorOptions::fit_every_updates = 0: must be >= 1"), std::string::npos)
      << log;
  log = run(exe + (out / "b").string() + " --config " + bad_key.string(), &status);
  EXPECT_NE(status, 0);
  EXPECT_NE(log.find("bad_key.toml:2: track.circle_fit.window_pointz: unknown key"), std::string::npos)
      << log;
  const auto bad_table = out / "bad_table.toml";  // the estimator's fit table is [track.circle_fit]
  std::ofstream(bad_table) << "[track.estimator.circle_fit]\nwindow_points = 40\n";
  log = run(exe + (out / "t").string() + " --config " + bad_table.string(), &status);
  EXPECT_NE(status, 0);
  EXPECT_NE(log.find("bad_table.toml:2: [track.estimator.circle_fit]: unknown table"), std::string::npos)
      << log;
  log = run(exe + (out / "c").string() + " --config " + good.string(), &status);
  ASSERT_EQ(status, 0) << log;
  log = run(exe + (out / "d").string() + " --config " + causal.string(), &status);
  ASSERT_EQ(status, 0) << log;
  EXPECT_NE(read_whole(out / "c" / "sections.csv"), read_whole(out / "d" / "sections.csv"));
}

// inspect reads the inspection stages' [inspect...] tables from --config: a value a stage refuses
// is refused up front naming its field, and a valid one changes the result (a constriction rule
// of 50 % area loss leaves dent_and_constriction's 15 % constriction unflagged).
TEST(InspectCommand, ReadsTheInspectionTablesOfTheConfig) {
  const auto dir = kSim / "dent_and_constriction";
  const auto out = fresh("pipescan_inspect_stage_config");
  fs::create_directories(out);
  const std::string exe = std::string(PIPESCAN_EXE) + " inspect " + dir.string() + " --out ";
  int status = 0;
  const auto bad = out / "bad.toml", lax = out / "lax.toml";
  std::ofstream(bad) << "[inspect.section_fit]\nbins = 30\n";
  std::ofstream(lax) << "[inspect.defects]\nconstriction_area_loss_pct = 50.0\n"
                        "constriction_deflection_pct = 50.0\n";
  std::string log = run(exe + (out / "a").string() + " --config " + bad.string(), &status);
  EXPECT_NE(status, 0);
  EXPECT_NE(log.find("[inspect.section_fit] SectionFitOptions::bins = 30"), std::string::npos) << log;
  log = run(exe + (out / "b").string() + " --config " + lax.string(), &status);
  ASSERT_EQ(status, 0) << log;
  log = run(exe + (out / "c").string(), &status);
  ASSERT_EQ(status, 0) << log;
  const auto codes = [](const fs::path& defects_json) {
    std::string all;
    for (const auto& d : nlohmann::json::parse(read_whole(defects_json)))
      all += d["code"].get<std::string>() + " ";
    return all;
  };
  EXPECT_NE(codes(out / "c" / "defects.json").find("MSC"), std::string::npos)
      << codes(out / "c" / "defects.json");
  EXPECT_EQ(codes(out / "b" / "defects.json").find("MSC"), std::string::npos)
      << codes(out / "b" / "defects.json");
}

// A Ping360 at its high gain in the 0.46 m pipe: its saturated ring-down reaches past the wall
// (0.26 m at 1 m range, as in the real gain-2 recordings), and inspect says the wall is hidden; at
// gain 0 (the bundled case) it does not.
TEST(InspectCommand, WarnsWhenTheRingDownHidesTheWall) {
  const auto out = fresh("pipescan_inspect_gain2");
  fs::create_directories(out);
  const auto scenario = out / "gain2.toml";
  std::ofstream(scenario)
      << "[sim]\nseed = 9\nduration_s = 6.0\n[sim.pipe]\nradius_m = 0.23\nlength_m = 4.0\n"
         "[sim.trajectory]\nstart_station_m = 1.0\nforward_speed_m_s = 0.2\n"
         "[sim.ping360]\nrange_m = 1.0\ngain_setting = 2\n";
  int status = 0;
  std::string log =
      run(std::string(PIPESCAN_EXE) + " simulate " + scenario.string() + " --out " + (out / "log").string(),
          &status);
  ASSERT_EQ(status, 0) << log;
  log =
      run(std::string(PIPESCAN_EXE) + " inspect " + (out / "log").string() + " --out " + (out / "a").string(),
          &status);
  // Nothing measured behind the ring-down: the inspection has failed, and says why.
  EXPECT_EQ(WEXITSTATUS(status), 1) << log;
  EXPECT_NE(log.find("failed: no reliable section"), std::string::npos) << log;
  EXPECT_NE(log.find("saturated ring-down (>= 200 counts) reaches the pipe radius (0.23 m)"),
            std::string::npos)
      << log;
  log = run(std::string(PIPESCAN_EXE) + " inspect " + (kSim / "straight_clean").string() + " --out " +
                (out / "b").string(),
            &status);
  ASSERT_EQ(status, 0) << log;
  EXPECT_EQ(log.find("saturated ring-down"), std::string::npos) << log;
}

}  // namespace
