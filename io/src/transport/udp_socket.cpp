#include "pipescan/io/transport/udp_socket.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>

namespace pipescan::io {
namespace {

constexpr const char* kField = "udp";

sockaddr_in to_sockaddr(const UdpEndpoint& e) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = e.address_be;
  a.sin_port = htons(e.port);
  return a;
}

UdpEndpoint from_sockaddr(const sockaddr_in& a) { return {a.sin_addr.s_addr, ntohs(a.sin_port)}; }

IoError udp_error(const UdpEndpoint& e, std::string what, int errno_value = 0) {
  return file_error(to_string(e), kField, std::move(what), errno_value);
}

}  // namespace

std::string to_string(const UdpEndpoint& endpoint) {
  char text[INET_ADDRSTRLEN] = {};
  in_addr a{};
  a.s_addr = endpoint.address_be;
  ::inet_ntop(AF_INET, &a, text, sizeof text);
  return std::string(text) + ":" + std::to_string(endpoint.port);
}

Result<UdpEndpoint> parse_udp_endpoint(std::string_view host, std::uint16_t port) {
  const std::string h = host == "localhost" ? std::string("127.0.0.1") : std::string(host);
  in_addr a{};
  if (::inet_pton(AF_INET, h.c_str(), &a) != 1)
    return tl::unexpected(located_message(std::string(kField) + ": '" + h + "' is not an IPv4 address"));
  return UdpEndpoint{a.s_addr, port};
}

Result<UdpEndpoint> parse_udp_endpoint(std::string_view host_colon_port) {
  const auto colon = host_colon_port.rfind(':');
  unsigned port = 0;
  const std::string_view digits = colon == std::string_view::npos ? "" : host_colon_port.substr(colon + 1);
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), port);
  if (digits.empty() || ec != std::errc() || end != digits.data() + digits.size() || port > UINT16_MAX)
    return tl::unexpected(located_message(std::string(kField) + ": '" + std::string(host_colon_port) +
                                          "' is not HOST:PORT with a port of 0..65535"));
  return parse_udp_endpoint(host_colon_port.substr(0, colon), static_cast<std::uint16_t>(port));
}

Result<UdpSocket> UdpSocket::bind(const UdpEndpoint& local) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) return tl::unexpected(udp_error(local, "cannot open a socket", errno));
  const sockaddr_in a = to_sockaddr(local);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    const int e = errno;
    ::close(fd);
    return tl::unexpected(udp_error(local, "cannot bind", e));
  }
  sockaddr_in bound{};
  socklen_t length = sizeof bound;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &length);
  return UdpSocket(fd, from_sockaddr(bound));
}

UdpSocket::UdpSocket(UdpSocket&& o) noexcept : fd_(o.fd_), local_(o.local_) { o.fd_ = -1; }
UdpSocket& UdpSocket::operator=(UdpSocket&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = o.fd_;
    local_ = o.local_;
    o.fd_ = -1;
  }
  return *this;
}
UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

Result<void> UdpSocket::send_to(const UdpEndpoint& to, std::span<const std::uint8_t> bytes) {
  const sockaddr_in a = to_sockaddr(to);
  for (;;) {
    const ssize_t n =
        ::sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&a), sizeof a);
    if (n >= 0) return {};
    if (errno != EINTR) return tl::unexpected(udp_error(to, "send failed", errno));
  }
}

Result<UdpEndpoint> local_address_towards(const UdpEndpoint& peer) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return tl::unexpected(udp_error(peer, "cannot open a socket", errno));
  const sockaddr_in to = to_sockaddr(peer);
  sockaddr_in local{};
  socklen_t length = sizeof local;
  const bool ok = ::connect(fd, reinterpret_cast<const sockaddr*>(&to), sizeof to) == 0 &&
                  ::getsockname(fd, reinterpret_cast<sockaddr*>(&local), &length) == 0;
  const int e = errno;
  ::close(fd);
  if (!ok) return tl::unexpected(udp_error(peer, "no route", e));
  return UdpEndpoint{local.sin_addr.s_addr, 0};
}

Result<void> UdpSocket::enable_broadcast() {
  const int on = 1;
  if (::setsockopt(fd_, SOL_SOCKET, SO_BROADCAST, &on, sizeof on) != 0)
    return tl::unexpected(udp_error(local_, "cannot enable broadcast", errno));
  return {};
}

std::optional<Datagram> UdpSocket::receive(std::span<std::uint8_t> buffer) {
  for (;;) {
    sockaddr_in from{};
    socklen_t length = sizeof from;
    const ssize_t n =
        ::recvfrom(fd_, buffer.data(), buffer.size(), 0, reinterpret_cast<sockaddr*>(&from), &length);
    if (n >= 0) return Datagram{from_sockaddr(from), static_cast<std::size_t>(n)};
    // ECONNREFUSED: an earlier send met a closed port (ICMP); the socket itself is fine.
    if (errno == EINTR || errno == ECONNREFUSED) continue;
    return std::nullopt;
  }
}

}  // namespace pipescan::io
