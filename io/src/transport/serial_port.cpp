#include "pipescan/io/transport/serial_port.h"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <charconv>
#include <utility>

namespace pipescan::io {
namespace {

constexpr const char* kField = "serial";
constexpr std::size_t kReadBytes = 4096;

struct Rate {
  unsigned baud;
  speed_t speed;
};
constexpr std::array kRates{
    Rate{9600, B9600},       Rate{19200, B19200},     Rate{38400, B38400},     Rate{57600, B57600},
    Rate{115200, B115200},   Rate{230400, B230400},   Rate{460800, B460800},   Rate{500000, B500000},
    Rate{576000, B576000},   Rate{921600, B921600},   Rate{1000000, B1000000}, Rate{1152000, B1152000},
    Rate{1500000, B1500000}, Rate{2000000, B2000000}, Rate{2500000, B2500000}, Rate{3000000, B3000000}};

std::string rate_list() {
  std::string text;
  for (const Rate& r : kRates) text += (text.empty() ? "" : ", ") + std::to_string(r.baud);
  return text;
}

const Rate* find_rate(unsigned baud) {
  for (const Rate& r : kRates)
    if (r.baud == baud) return &r;
  return nullptr;
}

// Raw 8N1 at `speed` (or the line's own speed when 0), no flow control, reads return at once.
bool make_raw(int fd, speed_t speed) {
  termios t{};
  if (::tcgetattr(fd, &t) != 0) return false;
  ::cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~static_cast<tcflag_t>(CRTSCTS | CSTOPB);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  if (speed != 0 && ::cfsetspeed(&t, speed) != 0) return false;
  return ::tcsetattr(fd, TCSANOW, &t) == 0;
}

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

}  // namespace

Result<SerialSpec> parse_serial_link(std::string_view spec) {
  const auto bad = [&](const std::string& why) {
    return tl::unexpected(located_message("link '" + std::string(spec) + "': " + why));
  };
  if (!spec.starts_with("serial:")) return bad("expected serial:PATH[:BAUD]");
  SerialSpec s;
  std::string_view rest = spec.substr(7);
  if (const auto colon = rest.rfind(':'); colon != std::string_view::npos) {
    const std::string_view digits = rest.substr(colon + 1);
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), s.baud);
    if (digits.empty() || ec != std::errc() || end != digits.data() + digits.size() || !find_rate(s.baud))
      return bad("baud '" + std::string(digits) + "' is not one of " + rate_list());
    rest = rest.substr(0, colon);
  }
  if (rest.empty()) return bad("no device path");
  s.path = std::string(rest);
  return s;
}

std::string to_string(const SerialSpec& spec) {
  return "serial:" + spec.path + ":" + std::to_string(spec.baud);
}

FdLink::FdLink(int fd, int hold_fd, int write_wait_ms)
    : fd_(fd), hold_fd_(hold_fd), write_wait_ms_(write_wait_ms), buffer_(kReadBytes) {}
FdLink::FdLink(FdLink&& o) noexcept
    : fd_(std::exchange(o.fd_, -1)),
      hold_fd_(std::exchange(o.hold_fd_, -1)),
      write_wait_ms_(o.write_wait_ms_),
      buffer_(std::move(o.buffer_)),
      send_failures_(o.send_failures_) {}
FdLink& FdLink::operator=(FdLink&& o) noexcept {
  if (this != &o) {
    close_fd(fd_);
    close_fd(hold_fd_);
    fd_ = std::exchange(o.fd_, -1);
    hold_fd_ = std::exchange(o.hold_fd_, -1);
    write_wait_ms_ = o.write_wait_ms_;
    buffer_ = std::move(o.buffer_);
    send_failures_ = o.send_failures_;
  }
  return *this;
}
FdLink::~FdLink() {
  close_fd(fd_);
  close_fd(hold_fd_);
}

bool FdLink::send(std::span<const std::uint8_t> bytes) {
  if (fd_ < 0) {
    ++send_failures_;
    return false;
  }
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
    if (n > 0) {
      bytes = bytes.subspan(static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    pollfd p{fd_, POLLOUT, 0};
    if (n < 0 && errno == EAGAIN && write_wait_ms_ > 0 && ::poll(&p, 1, write_wait_ms_) > 0) continue;
    ++send_failures_;
    return false;
  }
  return true;
}

void FdLink::receive(const BytesHandler& on_bytes) {
  while (fd_ >= 0) {
    const ssize_t n = ::read(fd_, buffer_.data(), buffer_.size());
    if (n > 0) {
      on_bytes(std::span<const std::uint8_t>(buffer_.data(), static_cast<std::size_t>(n)));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == EAGAIN) return;  // nothing waiting
    // A raw tty reads 0 when nothing waits (VMIN = VTIME = 0), and at a hang-up: poll tells which.
    pollfd p{fd_, POLLIN, 0};
    if (n == 0 && ::poll(&p, 1, 0) >= 0 && !(p.revents & (POLLHUP | POLLERR | POLLNVAL))) return;
    close_fd(fd_);  // the other end is gone (EIO, ENXIO, or a hang-up)
  }
}

namespace {
// The port opened raw at its rate, or -1 with errno set.
int open_raw(const SerialSpec& spec, speed_t speed) {
  const int fd = ::open(spec.path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return -1;
  if (!make_raw(fd, speed)) {
    const int e = errno;
    ::close(fd);
    errno = e;
    return -1;
  }
  ::tcflush(fd, TCIOFLUSH);  // what waited before we came is not ours
  return fd;
}
}  // namespace

void SerialPort::receive(const BytesHandler& on_bytes) {
  if (hung_up()) {
    const int fd = open_raw(spec_, find_rate(spec_.baud)->speed);
    if (fd < 0) return;
    adopt(fd);
    ++reopens_;
  }
  FdLink::receive(on_bytes);
}

Result<SerialPort> SerialPort::open(const SerialSpec& spec) {
  const Rate* rate = find_rate(spec.baud);
  if (!rate)
    return tl::unexpected(
        file_error(spec.path, kField, "baud " + std::to_string(spec.baud) + " is not one of " + rate_list()));
  const int fd = open_raw(spec, rate->speed);
  if (fd < 0)
    return tl::unexpected(file_error(
        spec.path, kField, "cannot open the serial port raw at " + std::to_string(spec.baud), errno));
  return SerialPort(fd, spec);
}

Result<PtyMaster> PtyMaster::open() {
  const int fd = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return tl::unexpected(file_error("/dev/ptmx", kField, "cannot open a pseudo-terminal", errno));
  std::array<char, 128> name{};
  if (::grantpt(fd) != 0 || ::unlockpt(fd) != 0 || ::ptsname_r(fd, name.data(), name.size()) != 0) {
    const int e = errno;
    ::close(fd);
    return tl::unexpected(file_error("/dev/ptmx", kField, "cannot unlock the pseudo-terminal", e));
  }
  const int slave = ::open(name.data(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (slave < 0 || !make_raw(slave, 0)) {
    const int e = errno;
    ::close(fd);
    if (slave >= 0) ::close(slave);
    return tl::unexpected(file_error(name.data(), kField, "cannot open the pseudo-terminal raw", e));
  }
  return PtyMaster(fd, slave, name.data());
}

}  // namespace pipescan::io
