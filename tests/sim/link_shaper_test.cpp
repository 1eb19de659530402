// The emulator's outgoing link: a serial line's rate delays each message by its bytes (10 bits a
// byte) and queues messages behind each other; without a rate they leave when due.
#include "pipescan/sim/emulator/link_shaper.h"

#include <gtest/gtest.h>

#include <vector>

namespace pipescan::sim {
namespace {

TEST(LinkShaper, ASerialLineDelaysEachMessageByItsBytes) {
  LinkOptions o;
  o.byte_stream = true;
  o.baud = 115200.0;
  LinkShaper line(o, 1);
  const std::vector<std::uint8_t> profile(690, 0x42);  // a 666-sample Ping360 device_data frame
  line.push(0.0, profile, {});
  EXPECT_NEAR(line.next_due_s(), 690 * 10 / 115200.0, 1e-9);  // 59.9 ms
  line.push(0.01, profile, {});                               // waits for the line
  std::size_t bytes = 0;
  line.pop_due(0.0598, [&](std::span<const std::uint8_t> d) { bytes += d.size(); });
  EXPECT_EQ(bytes, 0U);
  line.pop_due(0.06, [&](std::span<const std::uint8_t> d) { bytes += d.size(); });
  EXPECT_EQ(bytes, 690U);
  EXPECT_NEAR(line.next_due_s(), 2 * 690 * 10 / 115200.0, 1e-9);
}

TEST(LinkShaper, WithoutARateAMessageLeavesWhenDue) {
  LinkShaper udp({}, 1);
  udp.push(0.5, std::vector<std::uint8_t>(690, 1), {});
  EXPECT_DOUBLE_EQ(udp.next_due_s(), 0.5);
}

}  // namespace
}  // namespace pipescan::sim
