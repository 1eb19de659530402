#pragma once
// The host's side of the two sonars over a UDP bridge or a serial port (live-control.md §2.10-2.11). Ping360:
// one auto_transmit (firmware >= 3.3) or a transducer request per ping (the paper's mode, the next
// asked for when a profile arrives, re-asked after a silence); motor_off on stop. Ping1D:
// distance_simple asked at a fixed rate. Every frame received goes to on_frame (the recording) and
// each decoded message to on_message. Time is the caller's; not thread-safe.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <variant>

#include "pipescan/io/ping_protocol/messages.h"
#include "pipescan/io/ping_protocol/ping360_device.h"
#include "pipescan/io/ping_protocol/stream_parser.h"
#include "pipescan/io/transport/serial_port.h"
#include "pipescan/io/vehicle/udp_link.h"

namespace pipescan::io {

// The paper's sweep: 1 m range (666 samples of 80 ticks, 5 us pulse, gain 0, 750 kHz), a full turn in
// 10-grad (9 deg) steps.
inline constexpr ping::Ping360AutoTransmit kPaperSweep{1, 0, 5, 80, 750, 666, 0, 399, 10, 0};

struct Ping360LinkOptions {
  bool auto_transmit = true;  // false: one transducer request per ping
  ping::Ping360AutoTransmit settings = kPaperSweep;
  double request_timeout_s = 0.5;  // re-ask (or restart the sweep) after this silence
};

struct Ping1dLinkOptions {
  double request_rate_hz = 15.0;
};

// A sonar's link spec: "udpout:HOST:PORT", "udpin:ADDR:PORT" or "serial:PATH[:BAUD]".
using SonarLinkSpec = std::variant<UdpLinkSpec, SerialSpec>;
Result<SonarLinkSpec> parse_sonar_link(std::string_view spec);
Result<std::unique_ptr<ByteLink>> open_sonar_link(std::string_view spec);

using FrameHandler = std::function<void(double, std::span<const std::uint8_t>)>;
using MessageHandler = std::function<void(double, const ping::Message&)>;

class SonarLinkBase {
 public:
  ByteLink& link() { return *link_; }
  FrameHandler on_frame;
  MessageHandler on_message;

 protected:
  explicit SonarLinkBase(std::unique_ptr<ByteLink> link) : link_(std::move(link)) {}
  // Reads what arrived; returns the number of messages handed on.
  std::size_t read(double t_s);
  void send(const ping::Message& m);
  std::unique_ptr<ByteLink> link_;
  ping::StreamParser parser_;
  std::vector<std::uint8_t> out_;
};

class Ping360Link : public SonarLinkBase {
 public:
  static Result<Ping360Link> open(std::string_view spec, const Ping360LinkOptions& options = {});
  void start(double t_s);
  void stop(double t_s);
  void poll(double t_s);

 private:
  Ping360Link(std::unique_ptr<ByteLink> link, const Ping360LinkOptions& options)
      : SonarLinkBase(std::move(link)), options_(options) {}
  void request(double t_s);
  Ping360LinkOptions options_;
  bool running_ = false;
  ping::SweepState sweep_;  // where transducer requests are in the sweep
  double last_heard_s_ = 0.0;
};

class Ping1dLink : public SonarLinkBase {
 public:
  static Result<Ping1dLink> open(std::string_view spec, const Ping1dLinkOptions& options = {});
  void poll(double t_s);

 private:
  Ping1dLink(std::unique_ptr<ByteLink> link, const Ping1dLinkOptions& options)
      : SonarLinkBase(std::move(link)), options_(options) {}
  Ping1dLinkOptions options_;
  std::optional<double> next_request_s_;
};

}  // namespace pipescan::io
