#pragma once
// Finding a Ping360 on Ethernet (live-control.md §2.10): the text "Discovery" goes to UDP 30303 every
// resend_s until a Ping360 answers or timeout_s passes. The answer names the device, its maker, MAC
// and IP (zero-padded octets); the sonar itself listens on sonar_port. Blocks for up to the timeout.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pipescan/io/io_error.h"
#include "pipescan/io/transport/udp_socket.h"

namespace pipescan::io {

inline constexpr std::string_view kPing360DiscoveryRequest = "Discovery";
inline constexpr std::uint16_t kPing360DiscoveryPort = 30303;
inline constexpr std::uint16_t kPing360EthernetPort = 12345;

struct Ping360DiscoveryOptions {
  std::string broadcast = "255.255.255.255:30303";  // where "Discovery" goes
  std::uint16_t sonar_port = kPing360EthernetPort;  // where the found sonar listens
  double timeout_s = 3.0;                           // give up after this long
  double resend_s = 1.0;                            // ask again this often (Ping Viewer: 1 s)
};
std::vector<std::string> validate(const Ping360DiscoveryOptions& options);  // empty = valid

struct DiscoveredPing360 {
  std::string device, manufacturer, mac;  // "SONAR PING360", "Blue Robotics", "DE-AD-BE-EF-12-34"
  UdpEndpoint endpoint;                   // the IP with sonar_port
};

// A device's answer, or nullopt when it is not a Ping360's (no PING360 line, no IP address).
std::optional<DiscoveredPing360> parse_discovery_reply(std::string_view text, std::uint16_t sonar_port);
// The answer's text for a device (what the emulator sends).
std::string discovery_reply(const DiscoveredPing360& device);
// Broadcasts and waits; the error names the broadcast address and how long it waited.
Result<DiscoveredPing360> discover_ping360(const Ping360DiscoveryOptions& options);

}  // namespace pipescan::io
