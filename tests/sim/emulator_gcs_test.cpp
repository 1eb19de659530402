// What a ground station asks the emulator's ArduSub at connect, over real UDP on loopback: the whole
// parameter list, a parameter set and its echo, AUTOPILOT_VERSION by REQUEST_MESSAGE and by
// REQUEST_AUTOPILOT_CAPABILITIES, acks addressed to their sender, and a push link that the client
// answers from getting each message once.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "emulator_harness.h"

namespace pipescan::test {
namespace {

mav::CommandLong command(std::uint16_t id, float p1) {
  mav::CommandLong c;
  c.command = id;
  c.target_system = 1;
  c.target_component = 1;
  c.param1 = p1;
  return c;
}

mav::ParamSet param_set(const char* name, float value) {
  mav::ParamSet s;
  s.target_system = 1;
  s.target_component = 1;
  s.param_id = mav::to_param_id(name);
  s.param_value = value;
  s.param_type = 9;  // MAV_PARAM_TYPE_REAL32
  return s;
}

TEST(EmulatorGcs, TheParameterListComesWholeAndASetIsEchoedAsArduPilotDoes) {
  EmulatorHarness h;
  h.send_mavlink(mav::ParamRequestList{1, 1});
  h.run_for(0.2);
  std::map<std::uint16_t, std::string> listed;
  for (const auto& v : h.mavlink_of<mav::ParamValue>()) {
    EXPECT_EQ(v.param_count, 7U);
    listed[v.param_index] = std::string(mav::param_name(v.param_id));
  }
  ASSERT_EQ(listed.size(), 7U);  // indices 0..6, each once
  EXPECT_EQ(listed.rbegin()->first, 6U);
  EXPECT_EQ(listed.at(3), "JS_GAIN_DEFAULT");
  h.mavlink.clear();
  h.send_mavlink(param_set("JS_GAIN_DEFAULT", 0.75F));
  h.send_mavlink(param_set("JS_GAIN_DEFAULT", 9.0F));  // outside JS_GAIN_MIN/MAX: the old value stays
  h.send_mavlink(param_set("NO_SUCH_PARAM", 1.0F));    // ignored in silence
  h.send_mavlink(param_set("PILOT_SPEED_UP", 55.7F));  // an INT16: stored rounded
  h.send_mavlink(param_set("SYSID_MYGCS", 250.0F));    // a station takes the sticks
  h.run_for(0.2);
  std::vector<std::pair<std::string, float>> echoes;
  for (const auto& e : h.mavlink_of<mav::ParamValue>()) {
    EXPECT_EQ(e.param_index, 65535U);  // -1: a value sent because it changed, not listed
    echoes.emplace_back(std::string(mav::param_name(e.param_id)), e.param_value);
  }
  using E = decltype(echoes)::value_type;
  EXPECT_EQ(echoes, (std::vector<E>{{"JS_GAIN_DEFAULT", 0.75F},
                                    {"JS_GAIN_DEFAULT", 0.75F},
                                    {"PILOT_SPEED_UP", 56.0F},
                                    {"SYSID_MYGCS", 250.0F}}));
  h.mavlink.clear();
  h.send_mavlink(mav::ParamRequestList{0, 0});  // broadcast: ArduPilot's routing takes it too
  h.run_for(0.2);
  EXPECT_EQ(h.mavlink_of<mav::ParamValue>().size(), 7U);
}

TEST(EmulatorGcs, AutopilotVersionIsSentOnRequestAndAcksGoToTheirSender) {
  EmulatorHarness h;
  h.send_mavlink(command(mav::mav_cmd::kRequestMessage, static_cast<float>(mav::msgid::kAutopilotVersion)),
                 255, 190);
  h.run_for(0.2);
  h.send_mavlink(command(mav::mav_cmd::kRequestAutopilotCapabilities, 1.0F), 245, 1);
  h.send_mavlink(command(mav::mav_cmd::kRequestAutopilotCapabilities, 0.0F), 245, 1);
  h.send_mavlink(command(mav::mav_cmd::kComponentArmDisarm, 1.0F), 255, 190);
  h.run_for(0.2);
  const auto versions = h.mavlink_of<mav::AutopilotVersion>();
  ASSERT_EQ(versions.size(), 2U);
  EXPECT_EQ(versions[0].flight_sw_version >> 24, 4U);  // ArduSub 4.x
  EXPECT_TRUE(versions[0].capabilities & 8192U);       // MAV_PROTOCOL_CAPABILITY_MAVLINK2
  std::vector<std::tuple<std::uint16_t, std::uint8_t, std::uint8_t, std::uint8_t>> acks;
  for (const auto& a : h.mavlink_of<mav::CommandAck>())
    acks.emplace_back(a.command, a.result, a.target_system, a.target_component);
  using T = decltype(acks)::value_type;
  EXPECT_EQ(acks, (std::vector<T>{{512, mav::mav_result::kAccepted, 255, 190},
                                  {520, mav::mav_result::kAccepted, 245, 1},
                                  {520, mav::mav_result::kFailed, 245, 1},
                                  {400, mav::mav_result::kAccepted, 255, 190}}));
}

// BlueOS's client link: the emulator pushes to it; once the client answers from that port it is also
// the peer, and each message still arrives once (a duplicate is 255 lost packets to pymavlink).
TEST(EmulatorGcs, APushLinkThatAnswersGetsEachMessageOnce) {
  auto listener = io::UdpSocket::bind(*io::parse_udp_endpoint("127.0.0.1", 0));
  ASSERT_TRUE(listener);
  sim::EmulatorOptions o = loopback_options();
  o.ports.mavlink_push = io::to_string(listener->local());
  EmulatorHarness h(o);
  mav::FrameHeader header;
  header.sysid = 255;
  header.compid = 190;
  const auto hello = mav::encode(mav::Heartbeat{}, header);
  ASSERT_TRUE(listener->send_to(h.emulator->mavlink_endpoint(), hello));
  h.run_for(2.0);
  std::vector<std::uint8_t> buffer(65536);
  mav::StreamParser parser;
  std::vector<std::uint8_t> seqs;  // in arrival order: a duplicate follows its original
  while (auto d = listener->receive(buffer)) {
    parser.feed(std::span(buffer.data(), d->size));
    while (auto e = parser.next())
      if (e->frame) seqs.push_back(e->frame->seq);
  }
  ASSERT_GE(seqs.size(), 10U);
  for (std::size_t k = 1; k < seqs.size(); ++k)
    EXPECT_EQ(seqs[k], static_cast<std::uint8_t>(seqs[k - 1] + 1)) << "frame " << k;
}

}  // namespace
}  // namespace pipescan::test
