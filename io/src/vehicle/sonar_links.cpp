#include "pipescan/io/vehicle/sonar_links.h"

#include <algorithm>

#include "pipescan/io/ping_protocol/ping360_device.h"

namespace pipescan::io {

Result<SonarLinkSpec> parse_sonar_link(std::string_view spec) {
  if (spec.starts_with("serial:")) return parse_serial_link(spec);
  auto s = parse_udp_link(spec);
  if (!s) return tl::unexpected(located_message(s.error().what + " or serial:PATH[:BAUD]"));
  return *s;
}

Result<std::unique_ptr<ByteLink>> open_sonar_link(std::string_view spec) {
  auto parsed = parse_sonar_link(spec);
  if (!parsed) return tl::unexpected(parsed.error());
  if (const auto* serial = std::get_if<SerialSpec>(&*parsed)) {
    auto port = SerialPort::open(*serial);
    if (!port) return tl::unexpected(port.error());
    return std::make_unique<SerialPort>(std::move(*port));
  }
  auto link = UdpLink::open(std::get<UdpLinkSpec>(*parsed));
  if (!link) return tl::unexpected(link.error());
  return std::make_unique<UdpLink>(std::move(*link));
}

std::size_t SonarLinkBase::read(double t_s) {
  std::size_t messages = 0;
  link_->receive([&](std::span<const std::uint8_t> bytes) {
    parser_.feed(bytes);
    while (auto e = parser_.next()) {
      if (!e->frame) continue;
      const auto& f = *e->frame;
      if (on_frame)
        on_frame(t_s, std::span<const std::uint8_t>(f.payload.data() - ping::kHeaderSize, f.size()));
      auto m = ping::decode(f);
      if (!m) continue;
      ++messages;
      if (on_message) on_message(t_s, *m);
    }
  });
  return messages;
}

void SonarLinkBase::send(const ping::Message& m) {
  out_.clear();
  ping::append_encoded(out_, m);
  link_->send(out_);
}

Result<Ping360Link> Ping360Link::open(std::string_view spec, const Ping360LinkOptions& options) {
  auto link = open_sonar_link(spec);
  if (!link) return tl::unexpected(link.error());
  return Ping360Link(std::move(*link), options);
}

void Ping360Link::start(double t_s) {
  running_ = true;
  sweep_ = {};
  last_heard_s_ = t_s;
  if (options_.auto_transmit)
    send(options_.settings);
  else
    request(t_s);
}

void Ping360Link::stop(double) {
  running_ = false;
  send(ping::Ping360MotorOff{});
}

void Ping360Link::request(double) {
  const ping::Ping360AutoTransmit& s = options_.settings;
  ping::Ping360Transducer t;
  t.mode = s.mode;
  t.gain_setting = s.gain_setting;
  // The angle the firmware's own sweep would take next: the emulator and this link cannot disagree.
  t.angle = static_cast<std::uint16_t>(
      ping::next_sweep_angle_grad(ping::SweepRule::Firmware, s.start_angle, s.stop_angle, s.num_steps, sweep_));
  t.transmit_duration = s.transmit_duration;
  t.sample_period = s.sample_period;
  t.transmit_frequency = s.transmit_frequency;
  t.number_of_samples = s.number_of_samples;
  t.transmit = 1;
  send(t);
}

void Ping360Link::poll(double t_s) {
  const std::size_t heard = read(t_s);
  if (!running_) return;
  if (heard > 0) {
    last_heard_s_ = t_s;
    if (!options_.auto_transmit) request(t_s);
  } else if (t_s - last_heard_s_ > options_.request_timeout_s) {
    last_heard_s_ = t_s;
    if (options_.auto_transmit)
      send(options_.settings);
    else
      request(t_s);
  }
}

Result<Ping1dLink> Ping1dLink::open(std::string_view spec, const Ping1dLinkOptions& options) {
  auto link = open_sonar_link(spec);
  if (!link) return tl::unexpected(link.error());
  return Ping1dLink(std::move(*link), options);
}

void Ping1dLink::poll(double t_s) {
  read(t_s);
  if (next_request_s_ && t_s < *next_request_s_) return;
  send(ping::GeneralRequest{ping::id::kPing1dDistanceSimple});
  next_request_s_ = (next_request_s_ ? *next_request_s_ : t_s) + 1.0 / options_.request_rate_hz;
  if (*next_request_s_ < t_s) next_request_s_ = t_s;
}

}  // namespace pipescan::io
