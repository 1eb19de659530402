#pragma once
// pipescan-live's loop, one call at a time in the caller's clock (simulated in tests, the wall's on a
// vehicle): the three links in, the estimator on every profile, the supervisor's decision, and at the
// command rate the controller's sticks out (or neutral, or a disarm). Safe order on start: links up,
// neutral sticks flowing, mode, then arm if asked; on stop: neutral, then disarm. Dry run computes
// and records every command and sends none. docs/live.md.
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pipescan/core/centre/centring_controller.h"
#include "pipescan/core/control/live_supervisor.h"
#include "pipescan/core/control/stick_mapping.h"
#include "pipescan/io/vehicle/autopilot_link.h"
#include "pipescan/io/vehicle/ping360_discovery.h"
#include "pipescan/io/vehicle/sonar_links.h"
#include "pipescan/pipeline/inspection_options.h"
#include "pipescan/pipeline/inspection_pipeline.h"
#include "pipescan/pipeline/live_recorder.h"

namespace pipescan::pipeline {

// The controller's gains for a Heavy in a 46 cm pipe with a turn every 3.8 s (docs/live.md): gentler
// than the 2-D experiment's, since the estimate of a moving centre is a turn old.
core::CentringControllerOptions live_control_defaults();

inline constexpr std::string_view kDiscover = "discover";  // LiveOptions::ping360: find it on Ethernet

struct LiveOptions {
  std::string mavlink = "udpout:127.0.0.1:14550";  // BlueOS's GCS server link (or udpin: a client link)
  // Sonars: udpout:/udpin: (a BlueOS bridge) or serial:PATH[:BAUD]; the Ping360 also "discover"
  // (an Ethernet Ping360 found by ping360_discovery when the loop is created).
  std::string ping360 = "udpout:127.0.0.1:9092";
  std::string ping1d = "udpout:127.0.0.1:9090";
  io::Ping360DiscoveryOptions ping360_discovery;
  io::AutopilotLinkOptions autopilot;
  io::Ping360LinkOptions ping360_link;
  io::Ping1dLinkOptions ping1d_link;
  InspectionOptions estimator;  // radius, mounting, ranges, tracker: as for `track`
  core::CentringControllerOptions control = live_control_defaults();
  core::StickMappingOptions sticks;
  core::LiveSupervisorOptions supervisor;
  double command_rate_hz = 20.0;
  bool rc_override = false;  // RC_CHANNELS_OVERRIDE instead of MANUAL_CONTROL
  bool arm = false;          // never arms without it
  bool dry_run = false;      // compute and record, send no command
  std::uint32_t mode = 2;    // ArduSub ALT_HOLD
  // The along-pipe distance is dead-reckoned (no odometer): the speed follows the command through a
  // first-order lag to forward_speed_m_s while the forward command drives, to 0 otherwise. Measured in
  // the emulator (BlueROV2 Heavy dynamics) at the forward command's 0.2 of full surge: 0.456 m/s
  // steady, 63 % of it 0.6-0.7 s after the command.
  double forward_speed_m_s = 0.45;
  double forward_time_constant_s = 0.7;
  Eigen::Vector2d hull_half_size_m{0.169, 0.127};  // half width, half height: the wall clearance
  // Held for a close wall, the push away from it (a share of full thrust; supervisor.back_off_margin_m).
  double back_off_effort = 0.15;
};
std::vector<std::string> validate(const LiveOptions& options);  // empty = valid

struct LiveStatus {
  double t_s = 0.0;
  core::LiveDecision decision;
  io::AutopilotState vehicle;
  std::optional<PingOutput> estimate;
  core::CentringCommand command;
  bool backing_off = false;  // the last command was the push away from a close wall
  bool auto_resume = true;   // a watchdog hold ends by itself once clear (auto_resume_s > 0)
  core::Sticks sticks;
  double distance_m = 0.0;
  std::optional<double> wall_clearance_m;
  std::size_t profiles = 0, readings = 0, telemetry = 0, commands_sent = 0;  // telemetry: depth, attitude
  core::LiveReadings inputs;  // what the watchdogs were given: the last profile, reading, telemetry
  std::string mavlink_link, ping360_link, ping1d_link;             // what the links are ("discover" resolved)
  // connected, and a heartbeat, profile or reading within the last 3 s
  bool mavlink_up = false, ping360_up = false, ping1d_up = false;
};

class LiveLoop {
 public:
  static io::Result<std::unique_ptr<LiveLoop>> create(const LiveOptions& options,
                                                      LiveRecorder* recorder = nullptr);
  ~LiveLoop();
  void start(double t_s);
  void poll(double t_s);
  void stop(double t_s);  // operator stop; a second one disarms at once
  void pause(double t_s);
  void resume(double t_s);
  bool finished() const;  // stopped and the disarm sent
  const LiveStatus& status() const;
  // The links' descriptors, to wait on; asked anew each wait (a serial port reopened changes its).
  std::array<int, 3> fds();
  double next_command_s() const;

 private:
  struct Impl;
  explicit LiveLoop(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace pipescan::pipeline
