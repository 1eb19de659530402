#include "pipescan/io/vehicle/ping360_discovery.h"

#include <arpa/inet.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "pipescan/core/options_check.h"
#include "pipescan/io/transport/byte_link.h"

namespace pipescan::io {
namespace {

constexpr std::string_view kMacLabel = "MAC Address:-", kIpLabel = "IP Address:-";
constexpr std::size_t kReplyBytes = 1024;
constexpr std::uint32_t kLoopbackNet = 127;
constexpr double kMinResend_s = 0.01;

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r' || s.back() == '\0'))
    s.remove_suffix(1);
  return s;
}

// "192.168.012.034" -> 192.168.12.34: the device pads its octets, inet_pton would refuse them.
std::optional<std::uint32_t> padded_ipv4(std::string_view text) {
  unsigned octets[4] = {};
  char tail = 0;
  const std::string s(text);
  if (std::sscanf(s.c_str(), "%3u.%3u.%3u.%3u%c", &octets[0], &octets[1], &octets[2], &octets[3], &tail) != 4)
    return std::nullopt;
  std::uint32_t host = 0;
  for (unsigned o : octets) {
    if (o > 255) return std::nullopt;
    host = host << 8 | o;
  }
  return htonl(host);
}

}  // namespace

std::vector<std::string> validate(const Ping360DiscoveryOptions& o) {
  core::detail::OptionsCheck check("Ping360DiscoveryOptions");
  auto target = parse_udp_endpoint(o.broadcast);
  check.rule("broadcast", o.broadcast, target.has_value() && target->port != 0,
             "an IPv4 HOST:PORT, port > 0");
  check.rule("sonar_port", o.sonar_port, o.sonar_port != 0, "> 0");
  check.rule("timeout_s", o.timeout_s, std::isfinite(o.timeout_s) && o.timeout_s > 0.0 && o.timeout_s <= 60.0,
             "in (0, 60]");
  check.rule("resend_s", o.resend_s, std::isfinite(o.resend_s) && o.resend_s >= kMinResend_s, ">= 0.01");
  return check.messages();
}

std::optional<DiscoveredPing360> parse_discovery_reply(std::string_view text, std::uint16_t sonar_port) {
  DiscoveredPing360 d;
  std::optional<std::uint32_t> address;
  std::size_t plain_lines = 0;
  while (!text.empty()) {
    const auto end = text.find('\n');
    const std::string_view line = trim(text.substr(0, end));
    text = end == std::string_view::npos ? std::string_view() : text.substr(end + 1);
    if (line.empty()) continue;
    if (line.starts_with(kMacLabel)) {
      d.mac = std::string(trim(line.substr(kMacLabel.size())));
    } else if (line.starts_with(kIpLabel)) {
      address = padded_ipv4(trim(line.substr(kIpLabel.size())));
    } else if (plain_lines++ == 0) {
      d.device = std::string(line);
    } else {
      d.manufacturer = std::string(line);
    }
  }
  if (!address || d.device.find("PING360") == std::string::npos) return std::nullopt;
  d.endpoint = {*address, sonar_port};
  return d;
}

std::string discovery_reply(const DiscoveredPing360& d) {
  const std::uint32_t host = ntohl(d.endpoint.address_be);
  char ip[16];
  std::snprintf(ip, sizeof ip, "%03u.%03u.%03u.%03u", host >> 24, host >> 16 & 0xFF, host >> 8 & 0xFF,
                host & 0xFF);
  return d.device + "\r\n" + d.manufacturer + "\r\n" + std::string(kMacLabel) + " " + d.mac + "\r\n" +
         std::string(kIpLabel) + " " + ip + "\r\n";
}

Result<DiscoveredPing360> discover_ping360(const Ping360DiscoveryOptions& o) {
  if (const auto errors = validate(o); !errors.empty())
    return tl::unexpected(located_message(errors.front()));
  const UdpEndpoint target = *parse_udp_endpoint(o.broadcast);
  // A loopback target is answered on loopback; any other on the interface the broadcast leaves by.
  const bool loopback = (ntohl(target.address_be) >> 24) == kLoopbackNet;
  auto socket = UdpSocket::bind({loopback ? target.address_be : 0U, 0});
  if (!socket) return tl::unexpected(socket.error());
  if (auto ok = socket->enable_broadcast(); !ok) return tl::unexpected(ok.error());
  using Clock = std::chrono::steady_clock;
  const auto seconds = [](double s) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
  };
  const Clock::time_point deadline = Clock::now() + seconds(o.timeout_s);
  Clock::time_point next_send = Clock::now();
  std::string last_error;  // of the last failed send, for the message
  std::vector<std::uint8_t> buffer(kReplyBytes);
  const std::span request(reinterpret_cast<const std::uint8_t*>(kPing360DiscoveryRequest.data()),
                          kPing360DiscoveryRequest.size());
  const int fds[] = {socket->fd()};
  while (Clock::now() < deadline) {
    if (Clock::now() >= next_send) {
      if (auto sent = socket->send_to(target, request); !sent) last_error = sent.error().what;  // retried
      next_send += seconds(o.resend_s);
    }
    const auto wake = std::min(next_send, deadline);
    wait_readable(fds, std::chrono::duration_cast<std::chrono::microseconds>(wake - Clock::now()));
    while (auto d = socket->receive(buffer)) {
      const std::string_view text(reinterpret_cast<const char*>(buffer.data()), d->size);
      if (auto found = parse_discovery_reply(text, o.sonar_port)) return *found;
    }
  }
  char waited[32];
  std::snprintf(waited, sizeof waited, "%.1f s", o.timeout_s);
  return tl::unexpected(located_message("Ping360 discovery: no Ping360 answered \"Discovery\" at " +
                                        o.broadcast + " within " + waited +
                                        (last_error.empty() ? "" : " (the last send: " + last_error + ")")));
}

}  // namespace pipescan::io
