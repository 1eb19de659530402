#pragma once
// A non-blocking IPv4 UDP socket: bind to an address and port (0 = any free port), send a datagram
// to an endpoint, take the datagrams that have arrived. Errors name the address and the errno text.
// Move-only; not thread-safe.
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "pipescan/io/io_error.h"

namespace pipescan::io {

struct UdpEndpoint {
  std::uint32_t address_be = 0;  // IPv4, network byte order
  std::uint16_t port = 0;        // host byte order
  bool operator==(const UdpEndpoint&) const = default;
};
// "127.0.0.1:14550"; parses a dotted IPv4 address (or "localhost") and a port.
std::string to_string(const UdpEndpoint& endpoint);
Result<UdpEndpoint> parse_udp_endpoint(std::string_view host, std::uint16_t port);
Result<UdpEndpoint> parse_udp_endpoint(std::string_view host_colon_port);
// The local address this host sends from to reach `peer` (the routing table's choice; port 0).
Result<UdpEndpoint> local_address_towards(const UdpEndpoint& peer);

struct Datagram {
  UdpEndpoint from;
  std::size_t size = 0;  // bytes written into the caller's buffer (a longer datagram is cut)
};

class UdpSocket {
 public:
  static Result<UdpSocket> bind(const UdpEndpoint& local);
  UdpSocket(UdpSocket&&) noexcept;
  UdpSocket& operator=(UdpSocket&&) noexcept;
  ~UdpSocket();

  // The bound address (with the port the kernel chose for port 0).
  const UdpEndpoint& local() const { return local_; }
  // Sends one datagram; a full send buffer or an unreachable peer is an error for the caller to count.
  Result<void> send_to(const UdpEndpoint& to, std::span<const std::uint8_t> bytes);
  // The next datagram that has arrived, or nullopt when none is waiting.
  std::optional<Datagram> receive(std::span<std::uint8_t> buffer);
  // Lets send_to() reach a broadcast address (SO_BROADCAST).
  Result<void> enable_broadcast();
  int fd() const { return fd_; }

 private:
  UdpSocket(int fd, UdpEndpoint local) : fd_(fd), local_(local) {}
  int fd_ = -1;
  UdpEndpoint local_;
};

}  // namespace pipescan::io
