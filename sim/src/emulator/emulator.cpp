#include "pipescan/sim/emulator/emulator.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "pipescan/core/options_check.h"
#include "pipescan/io/mavlink/messages.h"
#include "pipescan/io/mavlink/stream_parser.h"
#include "pipescan/io/ping_protocol/stream_parser.h"
#include "pipescan/io/transport/serial_port.h"
#include "pipescan/io/vehicle/ping360_discovery.h"
#include "pipescan/io/vehicle/udp_link.h"

namespace pipescan::sim {
namespace {

namespace mav = io::mavlink;
namespace ping = io::ping;

constexpr std::size_t kReceiveBufferBytes = 65536;
constexpr double kStepTolerance_s = 1e-9;
constexpr std::uint8_t kVehicleSysid = 1;
constexpr const char* kEmulatedMac = "02-50-49-4E-47-33";  // locally administered
constexpr double kBatteryV = 16.0;
constexpr std::uint64_t kNavStream = 0x2545f4914f6cdd1dULL, kIncomingLossStream = 77;
// Seeds of the parts of one run, so that each draws from its own stream.
enum SeedPart : std::uint64_t {
  kWorldSeed = 1,
  kPing360Seed,
  kPing1dSeed,
  kMavLinkSeed,
  kPing360LinkSeed,
  kPing1dLinkSeed
};

std::uint64_t part_seed(int seed, SeedPart part) {
  return static_cast<std::uint64_t>(seed) * 1000003ULL + part;
}

// A device's side: a UDP port that answers its last sender (BlueOS's bridge), or a pty's master.
io::Result<std::unique_ptr<io::ByteLink>> open_port(const EmulatorPorts& ports, std::uint16_t port,
                                                    bool pty) {
  if (pty) {
    auto master = io::PtyMaster::open();
    if (!master) return tl::unexpected(master.error());
    return std::make_unique<io::PtyMaster>(std::move(*master));
  }
  auto endpoint = io::parse_udp_endpoint(ports.bind_address, port);
  if (!endpoint) return tl::unexpected(endpoint.error());
  auto link = io::UdpLink::open({true, *endpoint});
  if (!link) return tl::unexpected(link.error());
  return std::make_unique<io::UdpLink>(std::move(*link));
}

// A device's port and its link: what waits to go out.
struct Port {
  std::unique_ptr<io::ByteLink> io;
  LinkShaper link;
  FaultTarget target;
  io::UdpLink* udp() const { return dynamic_cast<io::UdpLink*>(io.get()); }
};

LinkOptions line(LinkOptions o, const EmulatorPorts& ports, bool pty) {
  if (pty) o.baud = static_cast<double>(ports.serial_baud);
  return o;
}

// Surge faults act through the water: they become the current's surges.
EmulatorOptions with_surges(EmulatorOptions o) {
  for (const Fault& f : o.faults)
    if (f.kind == FaultKind::Surge)
      o.vehicle.current.surge.push_back({f.start_s, f.duration_s, f.speed_m_s, f.ramp_s});
  return o;
}

}  // namespace

struct Emulator::Impl {
  EmulatorOptions options;
  PipeModel pipe;
  VehicleWorld world;
  ArduSubModel autopilot;
  TelemetryStreams telemetry;
  NavModel nav;
  Ping360Device ping360;
  Ping1dDevice ping1d;
  Port mav_port, p360_port, p1d_port;
  std::optional<io::UdpEndpoint> push;
  std::optional<io::UdpSocket> discovery;
  EmulatorRecorder* recorder = nullptr;
  mav::StreamParser mav_parser;
  ping::StreamParser p360_parser, p1d_parser;
  Rng incoming_loss;
  std::uint8_t mav_seq = 0;
  std::vector<std::uint8_t> rx_buffer = std::vector<std::uint8_t>(kReceiveBufferBytes);
  std::vector<DeviceReply> replies;
  std::vector<Ping360Ping> pings;
  std::vector<Ping1dReading> readings;
  std::vector<std::uint32_t> due_ids;
  std::vector<mav::Message> notices;
  std::size_t contacts_recorded = 0, steps = 0, steps_per_record = 1;
  MotorAxes last_axes;
  NavSample last_nav;
  EmulatorStats stats;

  Impl(const EmulatorOptions& o, std::unique_ptr<io::ByteLink> mav, std::unique_ptr<io::ByteLink> p360,
       std::unique_ptr<io::ByteLink> p1d)
      : options(o),
        pipe(o.pipe),
        world(pipe, o.vehicle, part_seed(o.seed, kWorldSeed)),
        autopilot(o.autopilot),
        telemetry(o.telemetry),
        nav(o.nav, part_seed(o.seed, kWorldSeed) ^ kNavStream),
        ping360(o.ping360, o.speed_of_sound_m_s, part_seed(o.seed, kPing360Seed)),
        ping1d(o.ping1d, o.speed_of_sound_m_s, part_seed(o.seed, kPing1dSeed)),
        mav_port{std::move(mav), LinkShaper({}, part_seed(o.seed, kMavLinkSeed)), FaultTarget::Mavlink},
        p360_port{
            std::move(p360),
            LinkShaper(line(o.sonar_link, o.ports, o.ports.ping360_pty), part_seed(o.seed, kPing360LinkSeed)),
            FaultTarget::Ping360},
        p1d_port{
            std::move(p1d),
            LinkShaper(line(o.sonar_link, o.ports, o.ports.ping1d_pty), part_seed(o.seed, kPing1dLinkSeed)),
            FaultTarget::Ping1d},
        incoming_loss(part_seed(o.seed, kWorldSeed), kIncomingLossStream) {
    steps_per_record = std::max<std::size_t>(
        1, static_cast<std::size_t>(std::lround(1.0 / (EmulatorRecorder::kVehicleRate_hz * world.step_s()))));
  }

  void send_mavlink(double t_s, const mav::Message& m);
  void receive_port(Port& port, double t_s);
  void replug(Port& port, bool pty, double t_s);
  void answer_discovery(double t_s);
  void on_mavlink(const mav::FrameView& frame, double t_s);
  void on_ping(Port& port, const ping::FrameView& frame, double t_s);
  void step_once();
  void devices(double t_s, const VehiclePose& pose);
  void send_replies(Port& port, void (EmulatorRecorder::*write_frame)(double, std::span<const std::uint8_t>));
  void stream_telemetry(double t_s);
  void record(double t_s);
  void flush(Port& port, double t_s);
};

io::Result<std::unique_ptr<Emulator>> Emulator::create(const EmulatorOptions& options_in,
                                                       EmulatorRecorder* recorder) {
  core::detail::throw_if_invalid(validate(options_in));
  const EmulatorOptions options = with_surges(options_in);
  auto mav = open_port(options.ports, options.ports.mavlink, false);
  if (!mav) return tl::unexpected(mav.error());
  auto p360 = open_port(options.ports, options.ports.ping360, options.ports.ping360_pty);
  if (!p360) return tl::unexpected(p360.error());
  auto p1d = open_port(options.ports, options.ports.ping1d, options.ports.ping1d_pty);
  if (!p1d) return tl::unexpected(p1d.error());
  auto impl = std::make_unique<Impl>(options, std::move(*mav), std::move(*p360), std::move(*p1d));
  if (!options.ports.mavlink_push.empty()) {
    auto push = io::parse_udp_endpoint(options.ports.mavlink_push);
    if (!push) return tl::unexpected(push.error());
    impl->push = *push;
  }
  if (options.ports.ping360_discovery) {
    auto at = io::parse_udp_endpoint(options.ports.bind_address, options.ports.discovery);
    if (!at) return tl::unexpected(at.error());
    auto socket = io::UdpSocket::bind(*at);
    if (!socket) return tl::unexpected(socket.error());
    impl->discovery = std::move(*socket);
  }
  impl->recorder = recorder;
  return std::unique_ptr<Emulator>(new Emulator(std::move(impl)));
}

Emulator::Emulator(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Emulator::~Emulator() = default;

void Emulator::Impl::send_mavlink(double t_s, const mav::Message& m) {
  mav::FrameHeader h;
  h.seq = mav_seq++;
  h.sysid = kVehicleSysid;
  h.compid = mav::mav_component::kAutopilot1;
  const std::vector<std::uint8_t> frame = mav::encode(m, h);
  if (recorder) recorder->mavlink_frame(t_s, frame);
  mav_port.link.push(t_s, frame, link_faults(options.faults, FaultTarget::Mavlink, t_s));
  ++stats.mavlink_out;
}

void Emulator::receive(double t_s) {
  Impl& s = *impl_;
  s.replug(s.p360_port, s.options.ports.ping360_pty, t_s);
  s.replug(s.p1d_port, s.options.ports.ping1d_pty, t_s);
  for (Port* port : {&s.mav_port, &s.p360_port, &s.p1d_port}) s.receive_port(*port, t_s);
  s.answer_discovery(t_s);
}

// An unplugged serial sonar's pty is closed (the host's port hangs up); plugged back, it is a new
// pty at a new path, as a USB adapter comes back as another ttyUSB.
void Emulator::Impl::replug(Port& port, bool pty, double t_s) {
  if (!pty) return;
  const bool unplugged = sensor_unplugged(options.faults, port.target, t_s);
  if (unplugged && port.io) port.io.reset();
  if (unplugged || port.io) return;
  if (auto master = io::PtyMaster::open()) port.io = std::make_unique<io::PtyMaster>(std::move(*master));
}

// An Ethernet Ping360 answers "Discovery" with its name, maker, MAC and IP, unless it is silent.
void Emulator::Impl::answer_discovery(double t_s) {
  if (!discovery) return;
  while (auto d = discovery->receive(rx_buffer)) {
    const std::string_view text(reinterpret_cast<const char*>(rx_buffer.data()), d->size);
    if (text != io::kPing360DiscoveryRequest || sensor_silent(options.faults, FaultTarget::Ping360, t_s))
      continue;
    // Bound to every interface, the sonar is at the address the asker reaches us by.
    auto address = io::parse_udp_endpoint(options.ports.bind_address, 0);
    if (address && address->address_be == 0) address = io::local_address_towards(d->from);
    const std::string reply = io::discovery_reply(
        {"SONAR PING360", "Blue Robotics", kEmulatedMac, address ? *address : io::UdpEndpoint{}});
    if (!discovery->send_to(d->from,
                            std::span(reinterpret_cast<const std::uint8_t*>(reply.data()), reply.size())))
      ++stats.send_failures;
  }
}

void Emulator::Impl::receive_port(Port& port, double t_s) {
  if (!port.io) return;
  port.io->receive([&](std::span<const std::uint8_t> bytes) {
    const LinkFaults faults = link_faults(options.faults, port.target, t_s);
    if (faults.loss_probability > 0.0 && incoming_loss.uniform() < faults.loss_probability) {
      ++stats.datagrams_dropped_in;
      return;
    }
    if (&port == &mav_port) {
      mav_parser.feed(bytes);
      while (auto e = mav_parser.next())
        if (e->frame) on_mavlink(*e->frame, t_s);
    } else {
      ping::StreamParser& parser = &port == &p360_port ? p360_parser : p1d_parser;
      parser.feed(bytes);
      while (auto e = parser.next())
        if (e->frame) on_ping(port, *e->frame, t_s);
    }
  });
}

void Emulator::Impl::on_mavlink(const mav::FrameView& frame, double t_s) {
  if (!frame.crc_checked) return;
  ++stats.mavlink_in;
  if (recorder) recorder->mavlink_frame(t_s, frame.bytes);
  const mav::Message m = mav::decode(frame);
  if (const auto* c = std::get_if<mav::CommandLong>(&m); c && c->target_system == kVehicleSysid) {
    if (auto ack = telemetry.command(*c, t_s)) {
      ack->target_system = frame.sysid;
      ack->target_component = frame.compid;
      return send_mavlink(t_s, *ack);
    }
  }
  for (mav::Message& reply : autopilot.handle(m, {frame.sysid, frame.compid}, t_s)) {
    if (auto* ack = std::get_if<mav::CommandAck>(&reply)) {  // ArduPilot acks to its sender
      ack->target_system = frame.sysid;
      ack->target_component = frame.compid;
    }
    send_mavlink(t_s, reply);
  }
}

void Emulator::Impl::on_ping(Port& port, const ping::FrameView& frame, double t_s) {
  if (sensor_silent(options.faults, port.target, t_s)) return;
  const bool p360 = &port == &p360_port;
  // A legacy request: an empty message of the wanted id (Ping Viewer's and brping's Ping1D getters).
  const bool legacy = frame.payload.empty() && (p360 ? Ping360Device::answers(frame.message_id)
                                                     : Ping1dDevice::answers(frame.message_id));
  auto message =
      legacy ? io::Result<ping::Message>(ping::GeneralRequest{frame.message_id}) : ping::decode(frame);
  if (!message) return;  // a malformed request: the device ignores it
  if (p360) {
    ++stats.ping360_in;
    ping360.receive(*message, t_s);
  } else {
    ++stats.ping1d_in;
    ping1d.receive(*message, t_s);
  }
}

void Emulator::advance_to(double t_s) {
  Impl& s = *impl_;
  while (s.world.t_s() + s.world.step_s() <= t_s + kStepTolerance_s) s.step_once();
  for (Port* port : {&s.mav_port, &s.p360_port, &s.p1d_port}) s.flush(*port, t_s);
}

void Emulator::Impl::step_once() {
  const double t0 = world.t_s(), dt = world.step_s();
  for (const Fault& f : options.faults)
    if (f.kind == FaultKind::Thruster)
      world.set_thruster_efficiency(f.motor - 1, f.active(t0) ? f.efficiency : 1.0);
  const VehiclePose pose = world.pose();
  last_nav = nav.sample(pose);
  const VehicleSense sense{last_nav.roll_rad,
                           last_nav.pitch_rad,
                           last_nav.yaw_rad,
                           last_nav.gyro_frd_rad_s.x(),
                           last_nav.gyro_frd_rad_s.y(),
                           last_nav.gyro_frd_rad_s.z(),
                           last_nav.depth_m,
                           -pose.velocity_world_m_s.z()};
  notices.clear();
  last_axes = autopilot.step(t0, dt, sense, notices);
  for (const mav::Message& n : notices) send_mavlink(t0, n);
  world.step(mix_heavy_pwm_us(last_axes));
  const double t1 = world.t_s();
  devices(t1, world.pose());
  stream_telemetry(t1);
  if (++steps % steps_per_record == 0) record(t1);
  if (recorder) recorder->tick(t1);
}

void Emulator::Impl::devices(double t_s, const VehiclePose& pose) {
  ping360.set_frozen(sensor_frozen(options.faults, FaultTarget::Ping360, t_s));
  ping360.set_blind(sensor_blind(options.faults, FaultTarget::Ping360, t_s));
  ping1d.set_frozen(sensor_frozen(options.faults, FaultTarget::Ping1d, t_s));
  replies.clear();
  pings.clear();
  ping360.advance(t_s, pipe, pose, replies, pings);
  send_replies(p360_port, &EmulatorRecorder::ping360_frame);
  for (const Ping360Ping& p : pings) {
    ++stats.ping360_pings;
    if (recorder && !sensor_silent(options.faults, FaultTarget::Ping360, p.sent_s)) recorder->ping(p);
  }
  replies.clear();
  readings.clear();
  ping1d.advance(t_s, pipe, pose, replies, readings);
  send_replies(p1d_port, &EmulatorRecorder::ping1d_frame);
  for (const Ping1dReading& r : readings) {
    ++stats.ping1d_readings;
    if (recorder && !sensor_silent(options.faults, FaultTarget::Ping1d, r.t_s)) recorder->reading(r);
  }
}

// A sonar's replies, unless it is silent then: recorded as it sent them, then onto its link.
void Emulator::Impl::send_replies(Port& port,
                                  void (EmulatorRecorder::*write_frame)(double,
                                                                        std::span<const std::uint8_t>)) {
  for (const DeviceReply& r : replies) {
    if (sensor_silent(options.faults, port.target, r.t_s)) continue;
    if (recorder) (recorder->*write_frame)(r.t_s, r.frame);
    port.link.push(r.t_s, r.frame, link_faults(options.faults, port.target, r.t_s));
  }
}

void Emulator::Impl::stream_telemetry(double t_s) {
  due_ids.clear();
  telemetry.due(t_s, due_ids);
  if (due_ids.empty()) return;
  VehicleTelemetry v;
  v.t_s = t_s;
  v.nav = last_nav;
  v.climb_m_s = world.pose().velocity_world_m_s.z();
  v.throttle_percent = 50.0 * (1.0 + last_axes.climb);
  v.battery_v = kBatteryV;
  v.heartbeat = autopilot.heartbeat();
  for (std::uint32_t id : due_ids)
    if (auto m = telemetry_message(id, v)) send_mavlink(t_s, *m);
}

void Emulator::Impl::record(double t_s) {
  const auto& contacts = world.contacts();
  stats.contacts = contacts.size();
  if (!recorder) return;
  for (; contacts_recorded < contacts.size(); ++contacts_recorded)
    recorder->contact(contacts[contacts_recorded]);
  recorder->vehicle(
      {t_s, world.state(), world.current_m_s(), autopilot.armed(), autopilot.mode(), world.thrust_n()});
}

void Emulator::Impl::flush(Port& port, double t_s) {
  io::UdpLink* udp = port.udp();
  port.link.pop_due(t_s, [&](std::span<const std::uint8_t> datagram) {
    if (!udp) {
      if (!port.io || !port.io->send(datagram)) ++stats.send_failures;
      ++stats.serial_writes;
      return;
    }
    if (udp->peer() && !udp->send(datagram)) ++stats.send_failures;  // none before the first request
    // The push address, unless the client answers from it: then it is the peer and has the datagram.
    const bool pushed_already = push && udp->peer() && *udp->peer() == *push;
    if (&port == &mav_port && push && !pushed_already && !udp->socket().send_to(*push, datagram))
      ++stats.send_failures;
  });
}

double Emulator::next_event_s() const {
  const Impl& s = *impl_;
  return std::min({s.world.t_s() + s.world.step_s(), s.mav_port.link.next_due_s(),
                   s.p360_port.link.next_due_s(), s.p1d_port.link.next_due_s()});
}

double Emulator::t_s() const { return impl_->world.t_s(); }
std::array<int, 4> Emulator::fds() {
  const auto fd = [](const Port& p) { return p.io ? p.io->fd() : -1; };
  return {fd(impl_->mav_port), fd(impl_->p360_port), fd(impl_->p1d_port),
          impl_->discovery ? impl_->discovery->fd() : -1};
}
namespace {
io::UdpEndpoint endpoint_of(const Port& port) {
  const io::UdpLink* udp = port.udp();
  return udp ? udp->socket().local() : io::UdpEndpoint{};
}
std::optional<std::string> serial_of(const Port& port) {
  const auto* pty = dynamic_cast<const io::PtyMaster*>(port.io.get());
  return pty ? std::optional<std::string>(pty->slave_path()) : std::nullopt;
}
}  // namespace
io::UdpEndpoint Emulator::mavlink_endpoint() const { return endpoint_of(impl_->mav_port); }
io::UdpEndpoint Emulator::ping360_endpoint() const { return endpoint_of(impl_->p360_port); }
io::UdpEndpoint Emulator::ping1d_endpoint() const { return endpoint_of(impl_->p1d_port); }
std::optional<std::string> Emulator::ping360_serial_path() const { return serial_of(impl_->p360_port); }
std::optional<std::string> Emulator::ping1d_serial_path() const { return serial_of(impl_->p1d_port); }
std::optional<io::UdpEndpoint> Emulator::discovery_endpoint() const {
  return impl_->discovery ? std::optional(impl_->discovery->local()) : std::nullopt;
}
const VehicleWorld& Emulator::world() const { return impl_->world; }
const ArduSubModel& Emulator::autopilot() const { return impl_->autopilot; }
const PipeModel& Emulator::pipe() const { return impl_->pipe; }
const EmulatorStats& Emulator::stats() const { return impl_->stats; }
const EmulatorOptions& Emulator::options() const { return impl_->options; }

}  // namespace pipescan::sim
