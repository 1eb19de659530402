// Every Ping protocol message: encode against hand-written bytes (field order and little-endian
// as in shared/research/ping-formats.md §2-3, from ping-protocol src/definitions/*.json), decode
// of the same bytes back, and the decode errors (short payloads, array counts that disagree).
#include "pipescan/io/ping_protocol/messages.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pipescan::io::ping {
namespace {

using Bytes = std::vector<std::uint8_t>;

// A frame written out by hand: 'B' 'R', the payload length, the two id bytes as given, src, dst,
// payload, and the checksum summed here (independently of frame.cpp).
Bytes hand_frame(std::uint8_t id_lo, std::uint8_t id_hi, const Bytes& payload, std::uint8_t src = 0) {
  Bytes f;
  f.reserve(payload.size() + kFrameOverhead);  // (building it from an initializer list trips GCC 12's -Warray-bounds)
  for (std::uint8_t b : {std::uint8_t{0x42}, std::uint8_t{0x52}, static_cast<std::uint8_t>(payload.size() & 0xFF),
                         static_cast<std::uint8_t>(payload.size() >> 8), id_lo, id_hi, src, std::uint8_t{0}}) {
    f.push_back(b);
  }
  f.insert(f.end(), payload.begin(), payload.end());
  unsigned sum = 0;
  for (std::uint8_t b : f) sum += b;
  f.push_back(static_cast<std::uint8_t>(sum & 0xFF));
  f.push_back(static_cast<std::uint8_t>((sum >> 8) & 0xFF));
  return f;
}

// The FrameView of a complete frame held in bytes (which must outlive it).
FrameView view_of(const Bytes& frame, std::uint64_t offset = 0) {
  FrameView v;
  v.message_id = static_cast<std::uint16_t>(frame[4] | (frame[5] << 8));
  v.src_device_id = frame[6];
  v.dst_device_id = frame[7];
  v.payload = std::span<const std::uint8_t>(frame).subspan(kHeaderSize, frame.size() - kFrameOverhead);
  v.offset = offset;
  return v;
}

template <class T>
T decode_as(const Bytes& frame) {
  auto decoded = decode(view_of(frame));
  EXPECT_TRUE(decoded.has_value()) << (decoded ? "" : to_string(decoded.error()));
  if (!decoded) return T{};
  EXPECT_TRUE(std::holds_alternative<T>(*decoded)) << "variant index " << decoded->index();
  return std::holds_alternative<T>(*decoded) ? std::get<T>(*decoded) : T{};
}

// Encodes message, compares with the hand-written frame, decodes the frame back as T and checks
// that re-encoding the decoded value gives the same bytes (so every field survived).
template <class T>
T check_both_ways(const T& message, const Bytes& expected_frame) {
  EXPECT_EQ(encode(message), expected_frame) << message_name(message_id(message));
  const T decoded = decode_as<T>(expected_frame);
  EXPECT_EQ(encode(decoded), expected_frame) << message_name(message_id(message));
  return decoded;
}

TEST(MessagesCommon, GeneralRequestIsTheSpecWorkedExample) {
  const Bytes spec{0x42, 0x52, 0x02, 0x00, 0x06, 0x00, 0x00, 0x00, 0x05, 0x00, 0xa1, 0x00};
  EXPECT_EQ(hand_frame(0x06, 0x00, {0x05, 0x00}), spec);  // the test's own helper agrees with the spec
  EXPECT_EQ(check_both_ways(GeneralRequest{id::kProtocolVersion}, spec).requested_id, 5);
}

TEST(MessagesCommon, AckNackAsciiText) {
  EXPECT_EQ(check_both_ways(Ack{0x0506}, hand_frame(0x01, 0x00, {0x06, 0x05})).acked_id, 0x0506);
  // Decoded text borrows the frame, so the frames are kept in variables.
  const Bytes nack_frame = hand_frame(0x02, 0x00, {0x14, 0x05, 'b', 'a', 'd', ' ', 'i', 'd'});
  const auto nack = check_both_ways(Nack{1300, "bad id"}, nack_frame);
  EXPECT_EQ(nack.nacked_id, 1300);
  EXPECT_EQ(nack.nack_message, "bad id");  // runs to the end of the payload, no NUL
  const Bytes text_frame = hand_frame(0x03, 0x00, {'h', 'i', '!'});
  EXPECT_EQ(check_both_ways(AsciiText{"hi!"}, text_frame).ascii_message, "hi!");
  const Bytes empty_text_frame = hand_frame(0x03, 0x00, {});
  EXPECT_EQ(check_both_ways(AsciiText{""}, empty_text_frame).ascii_message, "");
  const Bytes empty_nack_frame = hand_frame(0x02, 0x00, {0x07, 0x00});
  EXPECT_EQ(check_both_ways(Nack{7, ""}, empty_nack_frame).nack_message, "");
}

TEST(MessagesCommon, DeviceInformationAndProtocolVersion) {
  // The device_information of every real Ping360 log: Ping360, revision 'C', firmware 3.1.1.
  const auto info = check_both_ways(DeviceInformation{2, 67, 3, 1, 1, 0},
                                    hand_frame(0x04, 0x00, {0x02, 0x43, 0x03, 0x01, 0x01, 0x00}));
  EXPECT_EQ(info.device_type, 2);
  EXPECT_EQ(info.device_revision, 67);
  EXPECT_EQ(info.firmware_version_major, 3);
  EXPECT_EQ(info.firmware_version_minor, 1);
  EXPECT_EQ(info.firmware_version_patch, 1);
  const auto v = check_both_ways(ProtocolVersion{1, 2, 3, 0}, hand_frame(0x05, 0x00, {0x01, 0x02, 0x03, 0x00}));
  EXPECT_EQ(v.version_major, 1);
  EXPECT_EQ(v.version_minor, 2);
  EXPECT_EQ(v.version_patch, 3);
}

TEST(MessagesPing1d, SetCommands) {
  check_both_ways(Ping1dSetDeviceId{7}, hand_frame(0xe8, 0x03, {0x07}));
  const auto range = check_both_ways(Ping1dSetRange{0x01020304, 0x0A0B0C0D},
                                     hand_frame(0xe9, 0x03, {0x04, 0x03, 0x02, 0x01, 0x0D, 0x0C, 0x0B, 0x0A}));
  EXPECT_EQ(range.scan_start, 0x01020304u);
  EXPECT_EQ(range.scan_length, 0x0A0B0C0Du);
  // 1 500 000 mm/s = 0x0016E360.
  EXPECT_EQ(check_both_ways(Ping1dSetSpeedOfSound{1500000}, hand_frame(0xea, 0x03, {0x60, 0xe3, 0x16, 0x00}))
                .speed_of_sound,
            1500000u);
  check_both_ways(Ping1dSetModeAuto{1}, hand_frame(0xeb, 0x03, {0x01}));
  EXPECT_EQ(check_both_ways(Ping1dSetPingInterval{0x1234}, hand_frame(0xec, 0x03, {0x34, 0x12})).ping_interval,
            0x1234);
  check_both_ways(Ping1dSetGainSetting{3}, hand_frame(0xed, 0x03, {0x03}));  // u8 here, u32 in 1207/1212
  check_both_ways(Ping1dSetPingEnable{1}, hand_frame(0xee, 0x03, {0x01}));
}

TEST(MessagesPing1d, SpeedOfSoundAndDistanceSimple) {
  EXPECT_EQ(check_both_ways(Ping1dSpeedOfSound{1480000}, hand_frame(0xb3, 0x04, {0x40, 0x95, 0x16, 0x00}))
                .speed_of_sound,
            1480000u);
  const auto d = check_both_ways(Ping1dDistanceSimple{0x11223344, 87},
                                 hand_frame(0xbb, 0x04, {0x44, 0x33, 0x22, 0x11, 87}));
  EXPECT_EQ(d.distance, 0x11223344u);
  EXPECT_EQ(d.confidence, 87);
}

const Ping1dDistance kDistance{0x01020304, 0x0506, 0x0708, 0x090A0B0C, 0x0D0E0F10, 0x11121314, 0x15161718};
const Bytes kDistanceBytes{0x04, 0x03, 0x02, 0x01,   // distance u32
                           0x06, 0x05,               // confidence u16
                           0x08, 0x07,               // transmit_duration u16
                           0x0C, 0x0B, 0x0A, 0x09,   // ping_number u32
                           0x10, 0x0F, 0x0E, 0x0D,   // scan_start u32
                           0x14, 0x13, 0x12, 0x11,   // scan_length u32
                           0x18, 0x17, 0x16, 0x15};  // gain_setting u32

void expect_distance(const Ping1dDistance& d) {
  EXPECT_EQ(d.distance, kDistance.distance);
  EXPECT_EQ(d.confidence, kDistance.confidence);
  EXPECT_EQ(d.transmit_duration, kDistance.transmit_duration);
  EXPECT_EQ(d.ping_number, kDistance.ping_number);
  EXPECT_EQ(d.scan_start, kDistance.scan_start);
  EXPECT_EQ(d.scan_length, kDistance.scan_length);
  EXPECT_EQ(d.gain_setting, kDistance.gain_setting);
}

TEST(MessagesPing1d, Distance) {
  ASSERT_EQ(kDistanceBytes.size(), 24u);
  expect_distance(check_both_ways(kDistance, hand_frame(0xbc, 0x04, kDistanceBytes)));
}

TEST(MessagesPing1d, ProfileIsDistanceThenCountedData) {
  const Bytes samples{0xAA, 0xBB, 0xCC};
  Bytes payload = kDistanceBytes;
  payload.insert(payload.end(), {0x03, 0x00, 0xAA, 0xBB, 0xCC});  // profile_data_length u16, then the bytes
  const Bytes frame = hand_frame(0x14, 0x05, payload);
  const auto p = check_both_ways(Ping1dProfile{kDistance, samples}, frame);
  expect_distance(p.distance);
  EXPECT_EQ(Bytes(p.profile_data.begin(), p.profile_data.end()), samples);
  // An empty profile still carries its zero count.
  Bytes empty_payload = kDistanceBytes;
  empty_payload.insert(empty_payload.end(), {0x00, 0x00});
  EXPECT_TRUE(check_both_ways(Ping1dProfile{kDistance, {}}, hand_frame(0x14, 0x05, empty_payload)).profile_data.empty());
}

TEST(MessagesPing1d, ContinuousStartStop) {
  EXPECT_EQ(check_both_ways(Ping1dContinuousStart{1300}, hand_frame(0x78, 0x05, {0x14, 0x05})).id, 1300);
  EXPECT_EQ(check_both_ways(Ping1dContinuousStop{1300}, hand_frame(0x79, 0x05, {0x14, 0x05})).id, 1300);
}

TEST(MessagesPing360, DeviceDataMatchesTheFirstRealFrameOf10meterdata) {
  // 42 52 be 04 fc 08 02 00 | 01 00 c9 00 0b 00 58 00 ee 02 b0 04 b0 04 ... (ping-formats.md §1).
  Bytes intensity(1200);
  for (std::size_t i = 0; i < intensity.size(); ++i) intensity[i] = static_cast<std::uint8_t>(i * 7);
  Bytes payload{0x01, 0x00, 0xc9, 0x00, 0x0b, 0x00, 0x58, 0x00, 0xee, 0x02, 0xb0, 0x04, 0xb0, 0x04};
  payload.insert(payload.end(), intensity.begin(), intensity.end());
  const Bytes frame = hand_frame(0xfc, 0x08, payload, /*src=*/2);
  const Bytes head{0x42, 0x52, 0xbe, 0x04, 0xfc, 0x08, 0x02, 0x00, 0x01, 0x00, 0xc9,
                   0x00, 0x0b, 0x00, 0x58, 0x00, 0xee, 0x02, 0xb0, 0x04, 0xb0, 0x04};
  ASSERT_EQ(Bytes(frame.begin(), frame.begin() + 22), head);

  const Ping360DeviceData m{1, 0, 201, 11, 88, 750, 1200, intensity};
  EXPECT_EQ(encode(m, /*src_device_id=*/2), frame);
  const auto d = decode_as<Ping360DeviceData>(frame);
  EXPECT_EQ(d.mode, 1);
  EXPECT_EQ(d.gain_setting, 0);
  EXPECT_EQ(d.angle, 201);
  EXPECT_EQ(d.transmit_duration, 11);
  EXPECT_EQ(d.sample_period, 88);
  EXPECT_EQ(d.transmit_frequency, 750);
  EXPECT_EQ(d.number_of_samples, 1200);
  EXPECT_EQ(Bytes(d.data.begin(), d.data.end()), intensity);
  // Decoded arrays borrow the frame's bytes, they are not copies.
  EXPECT_EQ(d.data.data(), frame.data() + kHeaderSize + 14);
}

TEST(MessagesPing360, DeviceDataWithoutSamplesIsAMoveOnlyReply) {
  const auto d = check_both_ways(Ping360DeviceData{1, 1, 399, 5, 80, 740, 0, {}},
                                 hand_frame(0xfc, 0x08, {0x01, 0x01, 0x8f, 0x01, 0x05, 0x00, 0x50, 0x00, 0xe4,
                                                         0x02, 0x00, 0x00, 0x00, 0x00}));
  EXPECT_EQ(d.angle, 399);
  EXPECT_TRUE(d.data.empty());
}

TEST(MessagesPing360, AutoDeviceDataPutsNumberOfSamplesAfterTheAutoFields) {
  const Bytes samples{9, 8, 7};
  const Ping360AutoDeviceData m{1, 2, 0x0102, 0x0304, 0x0506, 0x0708, 0x090A, 0x0B0C, 0x0D, 0x0E, 3, samples};
  const Bytes payload{0x01, 0x02,   // mode, gain_setting
                      0x02, 0x01,   // angle
                      0x04, 0x03,   // transmit_duration
                      0x06, 0x05,   // sample_period
                      0x08, 0x07,   // transmit_frequency
                      0x0A, 0x09,   // start_angle
                      0x0C, 0x0B,   // stop_angle
                      0x0D, 0x0E,   // num_steps, delay
                      0x03, 0x00,   // number_of_samples (offset 16, unlike 2300's offset 10)
                      0x03, 0x00,   // data_length
                      9,    8,    7};
  const Bytes frame = hand_frame(0xfd, 0x08, payload);
  const auto d = check_both_ways(m, frame);
  EXPECT_EQ(d.angle, 0x0102);
  EXPECT_EQ(d.transmit_duration, 0x0304);
  EXPECT_EQ(d.sample_period, 0x0506);
  EXPECT_EQ(d.transmit_frequency, 0x0708);
  EXPECT_EQ(d.start_angle, 0x090A);
  EXPECT_EQ(d.stop_angle, 0x0B0C);
  EXPECT_EQ(d.num_steps, 0x0D);
  EXPECT_EQ(d.delay, 0x0E);
  EXPECT_EQ(d.number_of_samples, 3);
  EXPECT_EQ(Bytes(d.data.begin(), d.data.end()), samples);
}

TEST(MessagesPing360, ResetTransducerAutoTransmitMotorOff) {
  const auto r = check_both_ways(Ping360Reset{1, 0}, hand_frame(0x28, 0x0a, {0x01, 0x00}));
  EXPECT_EQ(r.bootloader, 1);

  const auto t = check_both_ways(
      Ping360Transducer{1, 2, 0x0102, 0x0304, 0x0506, 0x0708, 0x090A, 1, 0},
      hand_frame(0x29, 0x0a, {0x01, 0x02, 0x02, 0x01, 0x04, 0x03, 0x06, 0x05, 0x08, 0x07, 0x0A, 0x09, 0x01, 0x00}));
  EXPECT_EQ(t.gain_setting, 2);
  EXPECT_EQ(t.angle, 0x0102);
  EXPECT_EQ(t.number_of_samples, 0x090A);
  EXPECT_EQ(t.transmit, 1);

  // No angle field; number_of_samples before start/stop angle.
  const auto a = check_both_ways(Ping360AutoTransmit{1, 0, 0x0304, 0x0506, 0x0708, 0x090A, 0x0B0C, 0x0D0E, 10, 100},
                                 hand_frame(0x2a, 0x0a, {0x01, 0x00, 0x04, 0x03, 0x06, 0x05, 0x08, 0x07, 0x0A, 0x09,
                                                         0x0C, 0x0B, 0x0E, 0x0D, 10, 100}));
  EXPECT_EQ(a.transmit_duration, 0x0304);
  EXPECT_EQ(a.number_of_samples, 0x090A);
  EXPECT_EQ(a.start_angle, 0x0B0C);
  EXPECT_EQ(a.stop_angle, 0x0D0E);
  EXPECT_EQ(a.num_steps, 10);
  EXPECT_EQ(a.delay, 100);

  check_both_ways(Ping360MotorOff{}, Bytes{0x42, 0x52, 0x00, 0x00, 0x57, 0x0b, 0x00, 0x00, 0xf6, 0x00});
}

TEST(Messages, IdsAndNames) {
  EXPECT_EQ(message_id(Ping360DeviceData{}), 2300);
  EXPECT_EQ(message_id(Ping360AutoDeviceData{}), 2301);
  EXPECT_EQ(message_id(Ping1dProfile{}), 1300);
  EXPECT_EQ(message_id(Unknown{4242, {}}), 4242);
  EXPECT_EQ(message_name(id::kDeviceInformation), "device_information");
  EXPECT_EQ(message_name(id::kPing360DeviceData), "ping360.device_data");
  EXPECT_EQ(message_name(1234), "id 1234");
}

TEST(MessagesDecode, UnknownIdIsNotAnError) {
  const Bytes frame = hand_frame(0xd2, 0x04, {1, 2, 3});  // 1234: not a message this reader knows
  const auto u = decode_as<Unknown>(frame);
  EXPECT_EQ(u.message_id, 1234);
  EXPECT_EQ(Bytes(u.payload.begin(), u.payload.end()), (Bytes{1, 2, 3}));
  EXPECT_EQ(encode(u), frame);  // an Unknown re-encodes to its own frame
}

IoError decode_error(const Bytes& frame, std::uint64_t offset = 1000) {
  auto decoded = decode(view_of(frame, offset));
  EXPECT_FALSE(decoded.has_value());
  return decoded ? IoError{} : decoded.error();
}

TEST(MessagesDecode, ShortPayloadNamesTheFirstMissingField) {
  // 10 of device_data's 14 static bytes: number_of_samples (payload offset 10) is missing.
  const IoError e = decode_error(hand_frame(0xfc, 0x08, Bytes(10, 0)));
  EXPECT_EQ(e.field, "ping360.device_data.number_of_samples");
  EXPECT_EQ(e.offset, 1000 + kHeaderSize + 10);  // relative to the frame's stream offset
  EXPECT_NE(e.what.find("10"), std::string::npos) << e.what;

  EXPECT_EQ(decode_error(hand_frame(0x01, 0x00, {})).field, "ack.acked_id");
  EXPECT_EQ(decode_error(hand_frame(0x01, 0x00, {0x05})).field, "ack.acked_id");  // half a u16
  EXPECT_EQ(decode_error(hand_frame(0x04, 0x00, {2, 67, 3, 1, 1})).field, "device_information.reserved");
  EXPECT_EQ(decode_error(hand_frame(0x02, 0x00, {})).field, "nack.nacked_id");
  Bytes short_profile = kDistanceBytes;
  short_profile.resize(20);
  EXPECT_EQ(decode_error(hand_frame(0x14, 0x05, short_profile)).field, "ping1d.profile.gain_setting");
  EXPECT_EQ(decode_error(hand_frame(0x14, 0x05, kDistanceBytes)).field, "ping1d.profile.profile_data");
}

TEST(MessagesDecode, ArrayCountLargerThanThePayloadNamesTheArray) {
  // data_length 1200 but only 5 bytes follow (a truncated ping).
  Bytes payload{0x01, 0x00, 0xc9, 0x00, 0x0b, 0x00, 0x58, 0x00, 0xee, 0x02, 0xb0, 0x04, 0xb0, 0x04, 1, 2, 3, 4, 5};
  const IoError e = decode_error(hand_frame(0xfc, 0x08, payload));
  EXPECT_EQ(e.field, "ping360.device_data.data");
  EXPECT_EQ(e.offset, 1000 + kHeaderSize + 12);  // the count word
  EXPECT_NE(e.what.find("1200"), std::string::npos) << e.what;

  Bytes auto_payload(20, 0);
  auto_payload[18] = 4;  // data_length 4, nothing follows
  EXPECT_EQ(decode_error(hand_frame(0xfd, 0x08, auto_payload)).field, "ping360.auto_device_data.data");
}

TEST(MessagesDecode, ArrayCountSmallerThanThePayloadNamesTheArray) {
  // data_length 2 but 5 bytes follow: the count disagrees with payload_length.
  Bytes payload{0x01, 0x00, 0xc9, 0x00, 0x0b, 0x00, 0x58, 0x00, 0xee, 0x02, 0x05, 0x00, 0x02, 0x00, 1, 2, 3, 4, 5};
  const IoError e = decode_error(hand_frame(0xfc, 0x08, payload));
  EXPECT_EQ(e.field, "ping360.device_data.data");
  EXPECT_EQ(e.offset, 1000 + kHeaderSize + 12);
  EXPECT_NE(e.what.find("2"), std::string::npos) << e.what;

  Bytes profile = kDistanceBytes;
  profile.insert(profile.end(), {0x01, 0x00, 0xAA, 0xBB});
  EXPECT_EQ(decode_error(hand_frame(0x14, 0x05, profile)).field, "ping1d.profile.profile_data");
}

TEST(MessagesDecode, TrailingBytesAfterAFixedMessageNameThePayloadLength) {
  const IoError e = decode_error(hand_frame(0x01, 0x00, {0x05, 0x00, 0xFF}));
  EXPECT_EQ(e.field, "ack.payload_length");
  EXPECT_EQ(e.offset, 1000 + kHeaderSize + 2);
  EXPECT_EQ(decode_error(hand_frame(0x57, 0x0b, {0x00})).field, "ping360.motor_off.payload_length");
}

}  // namespace
}  // namespace pipescan::io::ping
