// Timeline: Ping360 and Ping1D logs and a tlog merged onto one clock: time order across logs with
// per-log offsets, depth/attitude interpolated to each ping (held and flagged near a gap, missing in it),
// Ping1D distances rescaled by the device's speed of sound, and a ping with a bad profile reported.
#include "pipescan/io/timeline/timeline.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <vector>

#include "pipescan/io/mavlink/tlog_record.h"
#include "pipescan/io/mavlink/tlog_writer.h"
#include "pipescan/io/ping_protocol/messages.h"
#include "pipescan/io/pingviewer/log_writer.h"

namespace pipescan::io::timeline {
namespace {

namespace fs = std::filesystem;
constexpr double kUnixStart = 1717243200.0;

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("pipescan_timeline_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

pingviewer::LogHeader header(pingviewer::SensorType type) {
  pingviewer::LogHeader h;
  h.sensor_type = type;
  return h;
}

void record(pingviewer::LogWriter& log, double t, const ping::Message& m) {
  std::vector<std::uint8_t> frame;
  ping::append_encoded(frame, m, 2, 0);
  ASSERT_TRUE(log.write_record(t, frame));
}

// Ping360 pings at 0.0, 0.1, ... 1.0 s (angle = 10 * index), a bad one (samples disagree) at 0.55 s.
fs::path write_ping360(const fs::path& dir) {
  const fs::path file = dir / "ping360.bin";
  auto log = pingviewer::LogWriter::create(file, header(pingviewer::SensorType::Ping360));
  EXPECT_TRUE(log);
  std::vector<std::uint8_t> data(200, 10);
  for (int i = 0; i <= 10; ++i) {
    ping::Ping360DeviceData d;
    d.angle = static_cast<std::uint16_t>(10 * i);
    d.sample_period = 80;
    d.transmit_duration = 5;
    d.transmit_frequency = 750;
    d.number_of_samples = 200;
    d.data = data;
    record(*log, 0.1 * i, d);
    if (i == 5) {
      d.number_of_samples = 300;  // disagrees with the 200 data bytes
      record(*log, 0.55, d);
    }
  }
  EXPECT_TRUE(log->close());
  return file;
}

// Ping1D distances at 0.05, 0.25, 0.45 ... (own clock), device speed of sound 1400 m/s.
fs::path write_ping1d(const fs::path& dir) {
  const fs::path file = dir / "ping1d.bin";
  auto log = pingviewer::LogWriter::create(file, header(pingviewer::SensorType::Ping1D));
  EXPECT_TRUE(log);
  record(*log, 0.0, ping::Ping1dSpeedOfSound{1400000});
  for (int i = 0; i < 5; ++i) {
    ping::Ping1dDistance d;
    d.distance = 1400;  // 1.4 m at 1400 m/s = 1.5 m at 1500 m/s
    d.confidence = static_cast<std::uint16_t>(i == 2 ? 0 : 100);
    record(*log, 0.05 + 0.2 * i, d);
  }
  EXPECT_TRUE(log->close());
  return file;
}

// Depth = 2 + t and roll = 0.1 t (sonar clock) every 0.05 s from 0.025 s (never on a ping's time),
// except a hole between 0.625 and 0.925 s.
// heartbeats: a HEARTBEAT (no navigation) after every 0.05 s step, also inside the gap, one of them
// stamped 30 s ahead (a jumped clock): the look-ahead must stop on them as on any record.
// imu: a SCALED_IMU2 with each sample, 100 mG starboard and -1 g down (a steady sideways push).
fs::path write_tlog(const fs::path& dir, bool heartbeats = false, bool imu = false) {
  const fs::path file = dir / (heartbeats ? "telemetry_hb.tlog"
                               : imu      ? "telemetry_imu.tlog"
                                          : "telemetry.tlog");
  auto tlog = mavlink::TlogWriter::create(file);
  EXPECT_TRUE(tlog);
  mavlink::FrameHeader h;
  h.sysid = 1;
  h.compid = 1;
  for (int i = 0; i <= 24; ++i) {
    const double t = 0.025 + 0.05 * i;
    if (heartbeats) {
      const double hb_t = t - 0.01;  // before the samples it precedes: the tlog's time never goes back
      EXPECT_TRUE(tlog->write(mavlink::tlog_timestamp_us(kUnixStart + hb_t), mavlink::Heartbeat{}, h));
    }
    if (t > 0.625 + 1e-9 && t < 0.925 - 1e-9) continue;
    const std::uint64_t stamp = mavlink::tlog_timestamp_us(kUnixStart + t);
    mavlink::ScaledPressure2 p;
    p.press_abs = static_cast<float>((101325.0 + 997.0 * 9.80665 * (2.0 + t)) / 100.0);
    EXPECT_TRUE(tlog->write(stamp, p, h));
    mavlink::Attitude a;
    a.roll = static_cast<float>(0.1 * t);
    EXPECT_TRUE(tlog->write(stamp, a, h));
    if (imu) {
      mavlink::ScaledImu2 m;
      m.yacc = 100;
      m.zacc = -1000;
      EXPECT_TRUE(tlog->write(stamp, m, h));
    }
  }
  // A record far ahead without navigation (a time only); one stamped before the record ahead of it
  // would be damage (a clock that goes back).
  if (heartbeats) {
    EXPECT_TRUE(tlog->write(mavlink::tlog_timestamp_us(kUnixStart + 31.0), mavlink::Heartbeat{}, h));
  }
  EXPECT_TRUE(tlog->close());
  return file;
}

struct Collected {
  std::vector<TimelineEvent> events;
  std::size_t errors = 0;
};

Collected collect(Timeline& timeline) {
  Collected c;
  while (auto item = timeline.next()) {
    if (!*item) {
      ++c.errors;
      continue;
    }
    c.events.push_back(**item);
    c.events.back().profile.intensity = {};  // borrowed: not valid after next()
  }
  return c;
}

TEST(Timeline, MergesLogsInTimeOrderWithOffsets) {
  const fs::path dir = temp_dir();
  const std::vector<SonarLogInput> logs{{write_ping360(dir), 0.0}, {write_ping1d(dir), 0.02}};
  auto timeline = Timeline::open(logs, std::nullopt);
  ASSERT_TRUE(timeline) << to_string(timeline.error());
  const Collected c = collect(**timeline);
  EXPECT_EQ(c.errors, 1u);  // the bad profile
  ASSERT_EQ(c.events.size(), 11u + 5u);
  for (std::size_t i = 1; i < c.events.size(); ++i) EXPECT_LE(c.events[i - 1].t_s, c.events[i].t_s);
  std::size_t ping1d = 0;
  for (const auto& e : c.events) {
    if (e.kind != EventKind::Ping1d) continue;
    EXPECT_NEAR(e.t_s, e.source_t_s + 0.02, 1e-9);
    EXPECT_EQ(e.source, 1u);
    EXPECT_NEAR(e.ping1d->distance_m, 1.5, 1e-9);
    EXPECT_EQ(e.ping1d->confidence_pct, ping1d == 2 ? 0 : 100);
    EXPECT_EQ(e.nav.depth_status, SampleStatus::Missing);  // no telemetry
    ++ping1d;
  }
  EXPECT_EQ((*timeline)->stats().ping360, 11u);
  EXPECT_EQ((*timeline)->stats().ping1d, 5u);
}

TEST(Timeline, InterpolatesHoldsAndMissesTelemetryAtEachPing) {
  const fs::path dir = temp_dir();
  NavInterpolatorOptions nav;
  nav.max_interpolation_gap_s = 0.1;
  nav.hold_limit_s = 0.12;
  TimelineOptions options;
  options.nav = nav;
  auto timeline = Timeline::open({{write_ping360(dir), 0.0}},
                                 TelemetryInput{write_tlog(dir), -kUnixStart, nullptr}, options);
  ASSERT_TRUE(timeline) << to_string(timeline.error());
  const Collected c = collect(**timeline);
  ASSERT_EQ(c.events.size(), 11u);
  for (const auto& e : c.events) {
    const double t = e.t_s;
    if (t < 0.01) {
      EXPECT_EQ(e.nav.depth_status, SampleStatus::Held) << t;  // before the first sample (0.025 s)
      EXPECT_NEAR(e.nav.depth_age_s, 0.025, 1e-3);
    } else if (t < 0.625 || t > 0.925) {
      ASSERT_EQ(e.nav.depth_status, SampleStatus::Interpolated) << t;
      EXPECT_NEAR(*e.nav.depth_m, 2.0 + t, 1e-3) << t;  // float hPa
      ASSERT_EQ(e.nav.attitude_status, SampleStatus::Interpolated) << t;
      EXPECT_NEAR(e.nav.attitude->roll_rad, 0.1 * t, 1e-6) << t;
    } else if (std::abs(t - 0.7) < 1e-6) {
      EXPECT_EQ(e.nav.depth_status, SampleStatus::Held) << t;  // 0.075 s after the 0.625 s sample
      EXPECT_NEAR(*e.nav.depth_m, 2.625, 1e-3);
      EXPECT_NEAR(e.nav.depth_age_s, -0.075, 1e-3);
    } else if (std::abs(t - 0.9) < 1e-6) {
      EXPECT_EQ(e.nav.depth_status, SampleStatus::Held) << t;  // 0.025 s before the 0.925 s sample
      EXPECT_NEAR(*e.nav.depth_m, 2.925, 1e-3);
    } else {
      EXPECT_EQ(e.nav.depth_status, SampleStatus::Missing) << t;  // 0.8 s: > 0.12 s from either side
    }
  }
  EXPECT_GT((*timeline)->stats().telemetry_samples, 0u);
  EXPECT_LT((*timeline)->stats().max_nav_buffered, 64u);
}

// The accelerometer's mean specific force since the previous Ping360 ping: the file's constant push at
// every ping whose interval the samples cover, none for the first ping or across the hole.
TEST(Timeline, EachPingGetsTheAccelerometersMeanSinceThePreviousPing) {
  const fs::path dir = temp_dir();
  TimelineOptions options;
  options.nav.max_interpolation_gap_s = 0.1;
  auto timeline = Timeline::open({{write_ping360(dir), 0.0}},
                                 TelemetryInput{write_tlog(dir, false, true), -kUnixStart, nullptr}, options);
  ASSERT_TRUE(timeline) << to_string(timeline.error());
  const Collected c = collect(**timeline);
  ASSERT_EQ(c.events.size(), 11u);
  int with_mean = 0;
  for (std::size_t k = 0; k < c.events.size(); ++k) {
    const auto& e = c.events[k];
    // Covered: the ping and the previous one inside the samples (0.025 s on), neither in the hole.
    const bool covered =
        k > 0 && c.events[k - 1].t_s > 0.025 && (e.t_s < 0.625 || c.events[k - 1].t_s > 0.925);
    EXPECT_EQ(e.nav.accel_mean_frd_m_s2.has_value(), covered) << e.t_s;
    if (!e.nav.accel_mean_frd_m_s2) continue;
    ++with_mean;
    const auto& f = *e.nav.accel_mean_frd_m_s2;
    EXPECT_NEAR(f[0], 0.0, 1e-9);
    EXPECT_NEAR(f[1], 0.1 * mavlink::kStandardGravity_m_s2, 1e-9) << e.t_s;
    EXPECT_NEAR(f[2], -mavlink::kStandardGravity_m_s2, 1e-9);
  }
  EXPECT_EQ(with_mean, 5);  // 0.2 to 0.6 s
}

// The clock alignment's decoded samples (TelemetryTrack) stand in for the file: every ping gets the
// same navigation, bit for bit, and the timeline reads the file only when they cannot.
TEST(Timeline, ADecodedTrackGivesTheSameNavigationAsTheFile) {
  const fs::path dir = temp_dir();
  const fs::path tlog = write_tlog(dir, true);
  const fs::path sonar = write_ping360(dir);
  auto track = TelemetryTrack::read(tlog, {});
  ASSERT_TRUE(track) << to_string(track.error());
  EXPECT_TRUE(track->complete());
  EXPECT_GT(track->size(), 0u);
  const auto decoded = std::make_shared<const TelemetryTrack>(std::move(*track));
  auto from_file = Timeline::open({{sonar, 0.0}}, TelemetryInput{tlog, -kUnixStart, nullptr});
  ASSERT_TRUE(from_file);
  const Collected a = collect(**from_file);
  // The file moved away: only the decoded samples can give the navigation now.
  fs::rename(tlog, dir / "telemetry.moved");
  auto from_track = Timeline::open({{sonar, 0.0}}, TelemetryInput{tlog, -kUnixStart, decoded});
  ASSERT_TRUE(from_track) << to_string(from_track.error());
  const Collected b = collect(**from_track);
  fs::rename(dir / "telemetry.moved", tlog);
  ASSERT_EQ(a.events.size(), b.events.size());
  EXPECT_EQ(a.errors, b.errors);
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    const NavAtTime &x = a.events[i].nav, &y = b.events[i].nav;
    EXPECT_EQ(x.depth_status, y.depth_status) << i;
    EXPECT_EQ(x.depth_m, y.depth_m) << i;
    EXPECT_EQ(x.attitude_status, y.attitude_status) << i;
    ASSERT_EQ(x.attitude.has_value(), y.attitude.has_value()) << i;
    if (x.attitude) {
      EXPECT_EQ(x.attitude->roll_rad, y.attitude->roll_rad) << i;
      EXPECT_EQ(x.attitude->yaw_rad, y.attitude->yaw_rad) << i;
    }
  }
  EXPECT_EQ((*from_file)->stats().telemetry_samples, (*from_track)->stats().telemetry_samples);
  EXPECT_EQ((*from_file)->stats().max_nav_buffered, (*from_track)->stats().max_nav_buffered);
  // Decoded with other units (another depth source): not used, the file is read (so depth is found).
  mavlink::TelemetryUnitsOptions other;
  other.depth_source = mavlink::DepthSource::VfrHudAlt;
  auto other_track = TelemetryTrack::read(tlog, other);
  ASSERT_TRUE(other_track);
  auto mismatched = Timeline::open(
      {{sonar, 0.0}},
      TelemetryInput{tlog, -kUnixStart, std::make_shared<const TelemetryTrack>(std::move(*other_track))});
  ASSERT_TRUE(mismatched);
  const Collected c = collect(**mismatched);
  ASSERT_EQ(c.events.size(), a.events.size());
  EXPECT_EQ(c.events[3].nav.depth_m, a.events[3].nav.depth_m);
}

// A Ping1D log's decoded readings (Ping1dTrack) stand in for the file: the same events in the same
// order, bit for bit (rescaled by the device's speed of sound in force at each); a log that also holds
// Ping360 profiles, or a damaged one, is not complete, and the timeline then reads the file.
TEST(Timeline, DecodedPing1dReadingsGiveTheSameEventsAsTheLog) {
  const fs::path dir = temp_dir();
  const fs::path ping1d = write_ping1d(dir), sonar = write_ping360(dir);
  auto track = Ping1dTrack::read(ping1d);
  ASSERT_TRUE(track) << to_string(track.error());
  EXPECT_TRUE(track->complete());
  EXPECT_EQ(track->size(), 5u);
  const auto decoded = std::make_shared<const Ping1dTrack>(std::move(*track));
  auto from_file = Timeline::open({{sonar, 0.0}, {ping1d, 0.02}}, std::nullopt);
  ASSERT_TRUE(from_file);
  const Collected a = collect(**from_file);
  // The log moved away: only the decoded readings can give the Ping1D events now.
  fs::rename(ping1d, dir / "ping1d.moved");
  auto from_track = Timeline::open({{sonar, 0.0}, {ping1d, 0.02, decoded}}, std::nullopt);
  ASSERT_TRUE(from_track) << to_string(from_track.error());
  const Collected b = collect(**from_track);
  fs::rename(dir / "ping1d.moved", ping1d);
  ASSERT_EQ(a.events.size(), b.events.size());
  EXPECT_EQ(a.errors, b.errors);
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    EXPECT_EQ(a.events[i].kind, b.events[i].kind) << i;
    EXPECT_EQ(a.events[i].t_s, b.events[i].t_s) << i;
    EXPECT_EQ(a.events[i].source, b.events[i].source) << i;
    ASSERT_EQ(a.events[i].ping1d.has_value(), b.events[i].ping1d.has_value()) << i;
    if (a.events[i].ping1d) {
      EXPECT_EQ(a.events[i].ping1d->distance_m, b.events[i].ping1d->distance_m) << i;
      EXPECT_EQ(a.events[i].ping1d->confidence_pct, b.events[i].ping1d->confidence_pct) << i;
    }
  }
  // The Ping360 log read as if it were a Ping1D log: its profiles make the track incomplete.
  auto mixed = Ping1dTrack::read(sonar);
  ASSERT_TRUE(mixed);
  EXPECT_FALSE(mixed->complete());
  // A damaged byte inside a record (its checksum fails): incomplete too.
  const fs::path damaged = dir / "ping1d_damaged.bin";
  fs::copy_file(ping1d, damaged, fs::copy_options::overwrite_existing);
  {
    std::fstream f(damaged, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(fs::file_size(damaged) - 10));
    f.put('\x5a');
  }
  auto broken = Ping1dTrack::read(damaged);
  ASSERT_TRUE(broken);
  EXPECT_FALSE(broken->complete());
}

// A damaged tlog decodes to an incomplete track; the timeline then reads the file and reports the
// damage, naming the file.
TEST(Timeline, ADamagedTlogsTrackIsIncompleteAndTheTimelineReportsTheDamage) {
  const fs::path dir = temp_dir();
  const fs::path tlog = write_tlog(dir);
  {
    std::fstream f(tlog, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(200);
    const char junk[7] = {'\x55', '\x13', '\x77', '\x01', '\x02', '\x03', '\x04'};
    f.write(junk, sizeof junk);
  }
  auto track = TelemetryTrack::read(tlog, {});
  ASSERT_TRUE(track);
  EXPECT_FALSE(track->complete());
  auto timeline = Timeline::open(
      {{write_ping360(dir), 0.0}},
      TelemetryInput{tlog, -kUnixStart, std::make_shared<const TelemetryTrack>(std::move(*track))});
  ASSERT_TRUE(timeline);
  std::size_t tlog_errors = 0;
  while (auto item = (*timeline)->next()) {
    if (!*item && item->error().file == tlog) ++tlog_errors;
  }
  EXPECT_GT(tlog_errors, 0u);
}

TEST(Timeline, MissingFileIsAnError) {
  auto timeline = Timeline::open({{"/nonexistent/ping360.bin", 0.0}}, std::nullopt);
  EXPECT_FALSE(timeline);
}

}  // namespace
}  // namespace pipescan::io::timeline
