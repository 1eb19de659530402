#pragma once
// A link that carries bytes both ways: a UDP peer, a serial port, a pseudo-terminal. send() what is
// ready, receive() what has arrived, fd() to wait on. wait_readable() blocks up to a timeout for any
// of several descriptors and allocates nothing. Not thread-safe.
#include <chrono>
#include <cstdint>
#include <functional>
#include <span>
#include <string>

namespace pipescan::io {

using BytesHandler = std::function<void(std::span<const std::uint8_t>)>;

class ByteLink {
 public:
  virtual ~ByteLink() = default;
  // False when nothing could take the bytes (no peer yet, a full line, a closed port).
  virtual bool send(std::span<const std::uint8_t> bytes) = 0;
  // Hands each chunk that has arrived to on_bytes; returns when nothing more is waiting.
  virtual void receive(const BytesHandler& on_bytes) = 0;
  virtual int fd() const = 0;
  // What the link is, for messages: "udpout:127.0.0.1:9092", "serial:/dev/ttyUSB0:115200".
  virtual std::string name() const = 0;
  virtual std::uint64_t send_failures() const = 0;
  // False while the link cannot carry anything: a serial port hung up, a udpin link with no peer yet.
  virtual bool connected() const = 0;
};

inline constexpr std::size_t kMaxWaitLinks = 8;
// True when one of the first kMaxWaitLinks descriptors is readable before the timeout.
bool wait_readable(std::span<const int> fds, std::chrono::microseconds timeout);

}  // namespace pipescan::io
