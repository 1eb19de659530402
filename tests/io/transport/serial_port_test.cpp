// The serial link: specs and their errors, a port that is not there, a raw byte path through a
// pseudo-terminal in both directions (no line discipline: CR, LF, ^C, XON and NUL pass untouched),
// and a port that hangs up and comes back behind the same (udev-style) symlink.
#include "pipescan/io/transport/serial_port.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace pipescan::io {
namespace {

std::vector<std::uint8_t> drain(ByteLink& link, std::size_t want) {
  std::vector<std::uint8_t> got;
  const int fds[] = {link.fd()};
  for (int i = 0; i < 50 && got.size() < want; ++i) {
    wait_readable(fds, std::chrono::milliseconds(20));
    link.receive([&](std::span<const std::uint8_t> b) { got.insert(got.end(), b.begin(), b.end()); });
  }
  return got;
}

TEST(SerialSpec, ParsesPathAndRate) {
  auto s = parse_serial_link("serial:/dev/ttyUSB0:2000000");
  ASSERT_TRUE(s) << s.error().what;
  EXPECT_EQ(s->path, "/dev/ttyUSB0");
  EXPECT_EQ(s->baud, 2000000U);
  auto d = parse_serial_link("serial:/dev/serial/by-id/usb-Blue_Robotics_Ping360");
  ASSERT_TRUE(d);
  EXPECT_EQ(d->baud, kDefaultSerialBaud);
  EXPECT_EQ(to_string(*s), "serial:/dev/ttyUSB0:2000000");
}

TEST(SerialSpec, NamesWhatIsWrong) {
  auto rate = parse_serial_link("serial:/dev/ttyUSB0:115000");
  ASSERT_FALSE(rate);
  EXPECT_NE(rate.error().what.find("baud '115000' is not one of 9600"), std::string::npos)
      << rate.error().what;
  EXPECT_NE(rate.error().what.find("3000000"), std::string::npos);
  EXPECT_FALSE(parse_serial_link("serial:"));
  EXPECT_FALSE(parse_serial_link("tty:/dev/ttyUSB0"));
}

TEST(SerialPort, AMissingPortNamesThePathAndTheReason) {
  auto p = SerialPort::open({"/dev/pipescan-no-such-tty", 115200});
  ASSERT_FALSE(p);
  const std::string text = to_string(p.error());
  EXPECT_NE(text.find("/dev/pipescan-no-such-tty"), std::string::npos) << text;
  EXPECT_NE(text.find("No such file"), std::string::npos) << text;
}

TEST(SerialPort, CarriesRawBytesBothWaysThroughAPty) {
  auto master = PtyMaster::open();
  ASSERT_TRUE(master) << to_string(master.error());
  auto port = SerialPort::open({master->slave_path(), 921600});
  ASSERT_TRUE(port) << to_string(port.error());
  EXPECT_EQ(port->name(), "serial:" + master->slave_path() + ":921600");
  // A Ping frame's start and the bytes a terminal would eat or translate.
  const std::array<std::uint8_t, 10> bytes{0x42, 0x52, 0x0D, 0x0A, 0x03, 0x11, 0x13, 0x00, 0x7F, 0xFF};
  ASSERT_TRUE(port->send(bytes));
  EXPECT_EQ(drain(*master, bytes.size()), std::vector<std::uint8_t>(bytes.begin(), bytes.end()));
  std::vector<std::uint8_t> big(5000);
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<std::uint8_t>(i * 7);
  ASSERT_TRUE(master->send(big));
  EXPECT_EQ(drain(*port, big.size()), big);
  EXPECT_GE(port->fd(), 0) << "an empty read is not a hang-up";
  EXPECT_EQ(port->send_failures(), 0U);
}

TEST(SerialPort, AClientMayComeAndGo) {
  auto master = PtyMaster::open();
  ASSERT_TRUE(master);
  for (int round = 0; round < 2; ++round) {
    auto port = SerialPort::open({master->slave_path(), 115200});
    ASSERT_TRUE(port) << round;
    const std::array<std::uint8_t, 3> hello{1, 2, static_cast<std::uint8_t>(round)};
    ASSERT_TRUE(port->send(hello));
    EXPECT_EQ(drain(*master, 3), std::vector<std::uint8_t>(hello.begin(), hello.end())) << round;
  }
}

TEST(SerialPort, OpensItsPathAgainAfterAHangUp) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("pipescan_serial_replug_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto link = dir / "ttyPING360";
  auto first = std::make_unique<PtyMaster>(std::move(*PtyMaster::open()));
  std::filesystem::remove(link);
  std::filesystem::create_symlink(first->slave_path(), link);
  auto port = SerialPort::open({link.string(), 115200});
  ASSERT_TRUE(port) << to_string(port.error());
  auto second = PtyMaster::open();  // where the adapter will come back: another pty
  ASSERT_TRUE(second);
  ASSERT_NE(second->slave_path(), first->slave_path());
  first.reset();  // the adapter is pulled
  port->receive([](std::span<const std::uint8_t>) {});
  EXPECT_EQ(port->fd(), -1) << "the hang-up is seen";
  port->receive([](std::span<const std::uint8_t>) {});
  EXPECT_EQ(port->fd(), -1) << "the pty behind the link is gone: nothing to open";
  const std::array<std::uint8_t, 2> ping{0x42, 0x52};
  EXPECT_FALSE(port->send(ping));
  std::filesystem::remove(link);  // it comes back; udev moves the link
  std::filesystem::create_symlink(second->slave_path(), link);
  port->receive([](std::span<const std::uint8_t>) {});
  ASSERT_GE(port->fd(), 0) << "reopened at the next receive";
  EXPECT_EQ(port->reopens(), 1U);
  ASSERT_TRUE(port->send(ping));
  EXPECT_EQ(drain(*second, 2), std::vector<std::uint8_t>(ping.begin(), ping.end()));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace pipescan::io
