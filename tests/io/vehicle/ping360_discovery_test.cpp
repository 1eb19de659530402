// Ethernet discovery's text: the reply Ping Viewer documents (zero-padded octets), replies that are
// not a Ping360's, our reply read back, bad options, and a broadcast nobody answers. The emulator
// answering it end to end is in tests/pipeline/live_closed_loop_test.cpp.
#include "pipescan/io/vehicle/ping360_discovery.h"

#include <gtest/gtest.h>

#include <chrono>

namespace pipescan::io {
namespace {

TEST(Ping360Discovery, ReadsTheDocumentedReply) {
  const char* reply =
      "SONAR PING360\r\nBlue Robotics\r\nMAC Address:- DE-AD-BE-EF-12-34\r\nIP Address:- 192.168.012.034\r\n";
  auto d = parse_discovery_reply(reply, kPing360EthernetPort);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->device, "SONAR PING360");
  EXPECT_EQ(d->manufacturer, "Blue Robotics");
  EXPECT_EQ(d->mac, "DE-AD-BE-EF-12-34");
  EXPECT_EQ(to_string(d->endpoint), "192.168.12.34:12345");
}

TEST(Ping360Discovery, IgnoresRepliesThatAreNotAPing360s) {
  EXPECT_FALSE(parse_discovery_reply("SONAR PING360\nBlue Robotics\nMAC Address:- 00-11\n", 12345));
  EXPECT_FALSE(parse_discovery_reply("WIZNET\nIP Address:- 192.168.2.10\n", 12345));
  EXPECT_FALSE(parse_discovery_reply("SONAR PING360\nIP Address:- 192.168.2.300\n", 12345));
  EXPECT_FALSE(parse_discovery_reply("", 12345));
}

TEST(Ping360Discovery, OurReplyReadsBack) {
  DiscoveredPing360 d{"SONAR PING360", "Blue Robotics", "02-50-49-4E-47-33",
                      *parse_udp_endpoint("10.0.7.1", 9)};
  const std::string text = discovery_reply(d);
  EXPECT_NE(text.find("IP Address:- 010.000.007.001"), std::string::npos) << text;
  auto back = parse_discovery_reply(text, 12345);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->mac, d.mac);
  EXPECT_EQ(to_string(back->endpoint), "10.0.7.1:12345");
}

TEST(Ping360Discovery, NamesBadOptions) {
  Ping360DiscoveryOptions o;
  o.broadcast = "255.255.255.255";
  o.timeout_s = 0.0;
  const auto errors = validate(o);
  ASSERT_EQ(errors.size(), 2U);
  EXPECT_NE(errors[0].find("broadcast"), std::string::npos) << errors[0];
  EXPECT_NE(errors[1].find("timeout_s"), std::string::npos) << errors[1];
}

TEST(Ping360Discovery, GivesUpAfterItsTimeoutNamingWhereItAsked) {
  auto silent = UdpSocket::bind(*parse_udp_endpoint("127.0.0.1", 0));  // hears, never answers
  ASSERT_TRUE(silent);
  Ping360DiscoveryOptions o;
  o.broadcast = to_string(silent->local());
  o.timeout_s = 0.3;
  o.resend_s = 0.1;
  const auto start = std::chrono::steady_clock::now();
  auto found = discover_ping360(o);
  const double waited_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_FALSE(found);
  EXPECT_NE(found.error().what.find(o.broadcast), std::string::npos) << found.error().what;
  EXPECT_GE(waited_s, 0.3);
  EXPECT_LT(waited_s, 1.0);
  std::vector<std::uint8_t> buffer(64);
  int asked = 0;
  while (auto d = silent->receive(buffer)) {
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(buffer.data()), d->size), kPing360DiscoveryRequest);
    ++asked;
  }
  EXPECT_GE(asked, 3);  // at 0, 0.1, 0.2 s (and perhaps 0.3)
}

}  // namespace
}  // namespace pipescan::io
