#include "pipescan/io/vehicle/udp_link.h"

#include <arpa/inet.h>

namespace pipescan::io {
namespace {
constexpr std::size_t kDatagramBytes = 65536;
constexpr std::uint32_t kLoopbackNet = 127;
}  // namespace

Result<UdpLinkSpec> parse_udp_link(std::string_view spec) {
  UdpLinkSpec s;
  std::string_view rest;
  if (spec.starts_with("udpin:")) {
    s.listen = true;
    rest = spec.substr(6);
  } else if (spec.starts_with("udpout:")) {
    rest = spec.substr(7);
  } else {
    return tl::unexpected(
        located_message("link '" + std::string(spec) + "': expected udpin:ADDR:PORT or udpout:HOST:PORT"));
  }
  auto endpoint = parse_udp_endpoint(rest);
  if (!endpoint)
    return tl::unexpected(located_message("link '" + std::string(spec) + "': " + endpoint.error().what));
  s.endpoint = *endpoint;
  return s;
}

std::string to_string(const UdpLinkSpec& spec) {
  return (spec.listen ? "udpin:" : "udpout:") + to_string(spec.endpoint);
}

Result<UdpLink> UdpLink::open(const UdpLinkSpec& spec) {
  // udpout: a free port on loopback for a loopback peer, on any interface for a vehicle.
  const bool loopback = (ntohl(spec.endpoint.address_be) >> 24) == kLoopbackNet;
  auto socket =
      UdpSocket::bind(spec.listen ? spec.endpoint : UdpEndpoint{loopback ? spec.endpoint.address_be : 0U, 0});
  if (!socket) return tl::unexpected(socket.error());
  return UdpLink(std::move(*socket), spec);
}

UdpLink::UdpLink(UdpSocket socket, UdpLinkSpec spec)
    : socket_(std::move(socket)), spec_(spec), buffer_(kDatagramBytes) {
  if (!spec_.listen) peer_ = spec_.endpoint;
}

bool UdpLink::send(std::span<const std::uint8_t> bytes) {
  if (!peer_) return false;
  if (socket_.send_to(*peer_, bytes)) return true;
  ++send_failures_;
  return false;
}

void UdpLink::receive(const BytesHandler& on_bytes) {
  while (auto d = socket_.receive(buffer_)) {
    if (spec_.listen)
      peer_ = d->from;
    else if (!(d->from == spec_.endpoint))
      continue;  // sends to nothing else, hears nothing else
    on_bytes(std::span<const std::uint8_t>(buffer_.data(), d->size));
  }
}

}  // namespace pipescan::io
