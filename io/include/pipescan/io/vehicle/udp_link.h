#pragma once
// One UDP link to a vehicle service, in BlueOS's two forms: "udpout:HOST:PORT" sends to a server
// endpoint (which learns our address from what we send first) from a free local port;
// "udpin:ADDR:PORT" binds that port and answers whoever last sent to it (a client endpoint pushing
// to us). Binds only what the spec names and sends only to its peer. Not thread-safe.
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "pipescan/io/transport/byte_link.h"
#include "pipescan/io/transport/udp_socket.h"

namespace pipescan::io {

struct UdpLinkSpec {
  bool listen = false;  // udpin
  UdpEndpoint endpoint;
};
// "udpout:127.0.0.1:9092", "udpin:0.0.0.0:14550"; an error names the spec.
Result<UdpLinkSpec> parse_udp_link(std::string_view spec);
std::string to_string(const UdpLinkSpec& spec);

class UdpLink final : public ByteLink {
 public:
  static Result<UdpLink> open(const UdpLinkSpec& spec);
  // Sends to the peer; false when there is none yet (udpin before the first datagram) or it failed.
  bool send(std::span<const std::uint8_t> bytes) override;
  // Hands each waiting datagram's bytes to on_bytes (only the peer's, for udpout).
  void receive(const BytesHandler& on_bytes) override;
  int fd() const override { return socket_.fd(); }
  bool connected() const override { return peer_.has_value(); }
  std::string name() const override { return to_string(spec_); }
  std::uint64_t send_failures() const override { return send_failures_; }
  UdpSocket& socket() { return socket_; }
  const UdpSocket& socket() const { return socket_; }
  const std::optional<UdpEndpoint>& peer() const { return peer_; }

 private:
  UdpLink(UdpSocket socket, UdpLinkSpec spec);
  UdpSocket socket_;
  UdpLinkSpec spec_;
  std::optional<UdpEndpoint> peer_;
  std::vector<std::uint8_t> buffer_;
  std::uint64_t send_failures_ = 0;
};

}  // namespace pipescan::io
