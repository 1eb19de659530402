#pragma once
// A serial port (a USB-serial Ping360 or Ping1D, or a pseudo-terminal) as a ByteLink: raw 8N1, no
// flow control, non-blocking, at one of the standard rates up to 3 Mbaud. Spec "serial:PATH[:BAUD]",
// 115200 when no rate is named. A port that hangs up (a USB adapter pulled) is opened again by its
// path at each receive() until it is back. Errors name the path, the field and errno's text. Move-only.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "pipescan/io/io_error.h"
#include "pipescan/io/transport/byte_link.h"

namespace pipescan::io {

inline constexpr unsigned kDefaultSerialBaud = 115200;

struct SerialSpec {
  std::string path;
  unsigned baud = kDefaultSerialBaud;
};
// "serial:/dev/ttyUSB0:2000000"; an error names the spec and the rates there are.
Result<SerialSpec> parse_serial_link(std::string_view spec);
std::string to_string(const SerialSpec& spec);

// Reads and writes of a descriptor this object owns: what the serial port and the pty share.
class FdLink : public ByteLink {
 public:
  FdLink(FdLink&&) noexcept;
  FdLink& operator=(FdLink&&) noexcept;
  ~FdLink() override;
  bool send(std::span<const std::uint8_t> bytes) override;
  void receive(const BytesHandler& on_bytes) override;
  int fd() const override { return fd_; }  // -1 while hung up
  bool connected() const override { return fd_ >= 0; }
  std::uint64_t send_failures() const override { return send_failures_; }

 protected:
  // write_wait_ms: how long a send waits for a full line to drain before it fails.
  FdLink(int fd, int hold_fd, int write_wait_ms);
  bool hung_up() const { return fd_ < 0; }
  void adopt(int fd) { fd_ = fd; }  // a reopened descriptor

 private:
  int fd_ = -1, hold_fd_ = -1, write_wait_ms_ = 0;
  std::vector<std::uint8_t> buffer_;
  std::uint64_t send_failures_ = 0;
};

class SerialPort final : public FdLink {
 public:
  static Result<SerialPort> open(const SerialSpec& spec);
  std::string name() const override { return to_string(spec_); }
  // Reads what arrived; while hung up, tries the path again first (one open() a call).
  void receive(const BytesHandler& on_bytes) override;
  std::uint64_t reopens() const { return reopens_; }

 private:
  static constexpr int kWriteWait_ms = 20;  // a full line buffer drains in well under this at 115200
  SerialPort(int fd, SerialSpec spec) : FdLink(fd, -1, kWriteWait_ms), spec_(std::move(spec)) {}
  SerialSpec spec_;
  std::uint64_t reopens_ = 0;
};

// A pseudo-terminal's master end: what a program writes to slave_path() arrives here. It keeps the
// slave open (raw) itself, so a client may come and go. The emulator serves its sonars on one.
class PtyMaster final : public FdLink {
 public:
  static Result<PtyMaster> open();
  const std::string& slave_path() const { return slave_path_; }
  std::string name() const override { return "pty:" + slave_path_; }

 private:
  PtyMaster(int fd, int slave_fd, std::string slave_path)
      : FdLink(fd, slave_fd, 0), slave_path_(std::move(slave_path)) {}
  std::string slave_path_;
};

}  // namespace pipescan::io
