// The MAVLink stream parser: chunking, signed frames, unknown ids, incompat flags, and resync after
// corruption at every offset of a small stream (every untouched frame is still delivered).
#include "pipescan/io/mavlink/stream_parser.h"

#include <gtest/gtest.h>

#include <map>
#include <vector>

#include "pipescan/io/mavlink/messages.h"
#include "test_vectors.h"

namespace pipescan::io::mavlink {
namespace {

using testing::hex;
using testing::section_1_9_vectors;
using testing::vector_stream;

struct Delivered {
  std::uint64_t offset;
  std::vector<std::uint8_t> bytes;
  bool crc_checked;
  std::uint32_t msgid;
  bool operator==(const Delivered&) const = default;
};

struct ParseRun {
  std::vector<Delivered> frames;
  std::vector<StreamProblem> problems;
  StreamParserStats stats;
};

// Feeds bytes in chunks of chunk bytes (0 = all at once), then finishes and drains.
ParseRun parse_all(std::span<const std::uint8_t> bytes, std::size_t chunk = 0,
                   const StreamParserOptions& options = {}) {
  StreamParser parser(options);
  ParseRun r;
  auto drain = [&] {
    while (auto e = parser.next()) {
      if (e->frame) {
        r.frames.push_back({e->frame->offset,
                            {e->frame->bytes.begin(), e->frame->bytes.end()},
                            e->frame->crc_checked,
                            e->frame->msgid});
      } else {
        r.problems.push_back(*e->problem);
      }
    }
  };
  if (chunk == 0) chunk = bytes.size() + 1;
  for (std::size_t i = 0; i < bytes.size(); i += chunk) {
    parser.feed(bytes.subspan(i, std::min(chunk, bytes.size() - i)));
    drain();
  }
  parser.finish();
  drain();
  r.stats = parser.stats();
  return r;
}

// Frame boundaries of the clean §1.9 stream.
std::vector<Delivered> clean_frames() {
  std::vector<Delivered> out;
  std::uint64_t offset = 0;
  for (const auto& v : section_1_9_vectors()) {
    out.push_back({offset, v.bytes, true, message_id(v.message)});
    offset += v.bytes.size();
  }
  return out;
}

void expect_counters_add_up(const ParseRun& r) {
  std::uint64_t problem_bytes = 0;
  for (const auto& p : r.problems) problem_bytes += p.length;
  EXPECT_EQ(r.stats.bytes_in, r.stats.frame_bytes + r.stats.bytes_skipped);
  EXPECT_EQ(problem_bytes, r.stats.bytes_skipped);
  EXPECT_EQ(r.stats.frames, r.frames.size());
  EXPECT_EQ(r.stats.frames, r.stats.frames_v1 + r.stats.frames_v2);
}

TEST(MavlinkStreamParser, DeliversEveryVectorOfACleanStreamInOrder) {
  const auto stream = vector_stream();
  const ParseRun r = parse_all(stream);
  EXPECT_EQ(r.frames, clean_frames());
  EXPECT_TRUE(r.problems.empty());
  EXPECT_EQ(r.stats.frames_v1, 2U);
  EXPECT_EQ(r.stats.frames_v2, 12U);
  EXPECT_EQ(r.stats.bytes_skipped, 0U);
  expect_counters_add_up(r);
}

TEST(MavlinkStreamParser, ChunkBoundariesAnywhereChangeNothing) {
  const auto stream = vector_stream();
  const auto expected = clean_frames();
  for (std::size_t chunk : {1, 2, 3, 7, 13, 64}) {
    const ParseRun r = parse_all(stream, chunk);
    EXPECT_EQ(r.frames, expected) << "chunk " << chunk;
    EXPECT_TRUE(r.problems.empty()) << "chunk " << chunk;
  }
  // One split at every offset.
  for (std::size_t split = 1; split < stream.size(); ++split) {
    StreamParser parser;
    std::vector<Delivered> got;
    auto drain = [&] {
      while (auto e = parser.next()) {
        ASSERT_TRUE(e->frame) << "split " << split;
        got.push_back(
            {e->frame->offset, {e->frame->bytes.begin(), e->frame->bytes.end()}, true, e->frame->msgid});
      }
    };
    parser.feed(std::span(stream).first(split));
    drain();
    parser.feed(std::span(stream).subspan(split));
    parser.finish();
    drain();
    EXPECT_EQ(got, expected) << "split " << split;
  }
}

TEST(MavlinkStreamParser, GarbageAroundFramesIsReportedOnceWithItsOffset) {
  auto stream = hex("00 11 22");
  const auto frame = section_1_9_vectors()[8].bytes;  // ATTITUDE
  stream.insert(stream.end(), frame.begin(), frame.end());
  const auto tail = hex("33 44");
  stream.insert(stream.end(), tail.begin(), tail.end());
  const ParseRun r = parse_all(stream);
  ASSERT_EQ(r.frames.size(), 1U);
  EXPECT_EQ(r.frames[0].offset, 3U);
  ASSERT_EQ(r.problems.size(), 2U);
  EXPECT_EQ(r.problems[0].kind, StreamProblem::Kind::Garbage);
  EXPECT_EQ(r.problems[0].offset, 0U);
  EXPECT_EQ(r.problems[0].length, 3U);
  EXPECT_EQ(r.problems[1].offset, 3U + frame.size());
  EXPECT_EQ(r.problems[1].length, 2U);
  expect_counters_add_up(r);
}

// Signs a copy of a §1.9 v2 frame: incompat bit set, CRC recomputed, 13 arbitrary signature bytes.
std::vector<std::uint8_t> signed_copy(const testing::Vector& v, std::uint8_t fill) {
  FrameHeader h = v.header;
  std::array<std::uint8_t, kSignatureSize> sig{};
  sig.fill(fill);
  h.signature = sig;
  return encode(v.message, h);
}

TEST(MavlinkStreamParser, SignedFramesArePassedOverWhole) {
  const auto vectors = section_1_9_vectors();
  std::vector<std::uint8_t> stream;
  // Signature bytes that look like frame starts must not be taken for frames.
  const auto a = signed_copy(vectors[8], kMagicV2);
  const auto b = signed_copy(vectors[1], kMagicV1);
  for (const auto* f : {&a, &vectors[0].bytes, &b, &vectors[9].bytes})
    stream.insert(stream.end(), f->begin(), f->end());
  for (std::size_t chunk : {0, 1, 5}) {
    const ParseRun r = parse_all(stream, chunk);
    ASSERT_EQ(r.frames.size(), 4U);
    EXPECT_TRUE(r.problems.empty());
    EXPECT_EQ(r.stats.signed_frames, 2U);
    EXPECT_EQ(r.frames[0].bytes, a);
    EXPECT_EQ(r.frames[1].offset, a.size());
    EXPECT_EQ(r.frames[2].bytes, b);
    expect_counters_add_up(r);
  }
  // The signed frame decodes like the unsigned one.
  StreamParser parser;
  parser.feed(a);
  parser.finish();
  const auto e = parser.next();
  ASSERT_TRUE(e && e->frame);
  EXPECT_TRUE(e->frame->is_signed());
  EXPECT_EQ(e->frame->signature.size(), kSignatureSize);
  EXPECT_EQ(decode(*e->frame), vectors[8].message);
}

TEST(MavlinkStreamParser, UnknownIncompatFlagsAreDroppedAndRescanned) {
  auto bad = section_1_9_vectors()[8].bytes;
  bad[2] = 0x02;  // an incompat bit we do not understand
  auto stream = bad;
  const auto good = section_1_9_vectors()[9].bytes;
  stream.insert(stream.end(), good.begin(), good.end());
  const ParseRun r = parse_all(stream);
  ASSERT_EQ(r.frames.size(), 1U);
  EXPECT_EQ(r.frames[0].offset, bad.size());
  ASSERT_EQ(r.problems.size(), 1U);
  EXPECT_EQ(r.problems[0].kind, StreamProblem::Kind::IncompatFlags);
  EXPECT_EQ(r.problems[0].length, bad.size());
  EXPECT_EQ(r.stats.incompat_failures, 1U);
}

TEST(MavlinkStreamParser, V1FrameWithAWrongLengthIsALengthFailure) {
  auto bad = section_1_9_vectors()[12].bytes;  // v1 HEARTBEAT, len 9
  bad[1] = 8;
  const ParseRun r = parse_all(bad);
  EXPECT_TRUE(r.frames.empty());
  ASSERT_EQ(r.problems.size(), 1U);
  EXPECT_EQ(r.problems[0].kind, StreamProblem::Kind::Length);
  EXPECT_EQ(r.stats.length_failures, 1U);
}

// A frame of an id nobody here knows (as another dialect would send), with a CRC_EXTRA of 0.
std::vector<std::uint8_t> unknown_frame(std::uint32_t id, std::uint8_t seq) {
  std::vector<std::uint8_t> out;
  FrameHeader h;
  h.seq = seq;
  const std::vector<std::uint8_t> payload = {1, 2, 3, 4, 5};
  append_frame(out, h, id, 0, payload, payload.size());
  return out;
}

TEST(MavlinkStreamParser, UnknownIdFollowedByAFrameIsDeliveredUnchecked) {
  const auto u = unknown_frame(50000, 0);
  auto stream = u;
  const auto good = section_1_9_vectors()[8].bytes;
  stream.insert(stream.end(), good.begin(), good.end());
  stream.insert(stream.end(), u.begin(), u.end());  // last: ends the stream
  const ParseRun r = parse_all(stream);
  ASSERT_EQ(r.frames.size(), 3U);
  EXPECT_FALSE(r.frames[0].crc_checked);
  EXPECT_EQ(r.frames[0].msgid, 50000U);
  EXPECT_TRUE(r.frames[1].crc_checked);
  EXPECT_FALSE(r.frames[2].crc_checked);
  EXPECT_EQ(r.stats.unknown_id_frames, 2U);
  EXPECT_TRUE(r.problems.empty());
  expect_counters_add_up(r);
}

TEST(MavlinkStreamParser, UnknownIdFollowedByGarbageIsRescanned) {
  auto stream = unknown_frame(50000, 0);
  stream.push_back(0x00);
  const auto good = section_1_9_vectors()[8].bytes;
  stream.insert(stream.end(), good.begin(), good.end());
  const ParseRun r = parse_all(stream);
  ASSERT_EQ(r.frames.size(), 1U);
  EXPECT_TRUE(r.frames[0].crc_checked);
  ASSERT_EQ(r.problems.size(), 1U);
  EXPECT_EQ(r.problems[0].kind, StreamProblem::Kind::UnknownId);
  EXPECT_EQ(r.stats.unknown_id_rejects, 1U);
  expect_counters_add_up(r);
}

TEST(MavlinkStreamParser, UnknownIdCanNeverSwallowACheckedFrame) {
  // A stray 0xFD whose "frame" would end exactly on a later frame's magic, covering an intact one.
  const auto a = section_1_9_vectors()[8].bytes;  // 28 bytes
  const auto b = section_1_9_vectors()[0].bytes;  // 21 bytes
  // The stray header (10 bytes, msgid 50000) claims 12 + len bytes: len = a.size() - 2 makes its end
  // land on b's magic, so only the check for frames inside it can refuse it.
  std::vector<std::uint8_t> stream = {
      kMagicV2, static_cast<std::uint8_t>(a.size() - 2), 0, 0, 0, 9, 9, 0x50, 0xC3, 0x00};
  stream.insert(stream.end(), a.begin(), a.end());
  stream.insert(stream.end(), b.begin(), b.end());
  const ParseRun r = parse_all(stream);
  std::vector<std::uint32_t> checked;
  for (const auto& f : r.frames) {
    if (f.crc_checked) checked.push_back(f.msgid);
  }
  EXPECT_EQ(checked, (std::vector<std::uint32_t>{30, 0}));
  expect_counters_add_up(r);
  // With unknown ids refused outright the result is the same.
  StreamParserOptions strict;
  strict.accept_unknown_ids = false;
  EXPECT_EQ(parse_all(stream, 0, strict).frames.size(), 2U);
}

TEST(MavlinkStreamParser, AdditionalCrcExtrasMakeAnotherDialectsIdsChecked) {
  const auto u = unknown_frame(50000, 0);  // framed with CRC_EXTRA 0
  StreamParserOptions options;
  options.additional_crc_extras = {{50000, 0, 5}};
  ParseRun r = parse_all(u, 0, options);
  ASSERT_EQ(r.frames.size(), 1U);
  EXPECT_TRUE(r.frames[0].crc_checked);
  options.additional_crc_extras = {{50000, 1, 0}};  // wrong CRC_EXTRA: a CRC failure
  r = parse_all(u, 0, options);
  EXPECT_TRUE(r.frames.empty());
  EXPECT_EQ(r.stats.crc_failures, 1U);
}

TEST(MavlinkStreamParser, TruncatedTailIsReportedAtFinish) {
  auto stream = section_1_9_vectors()[8].bytes;
  const auto second = section_1_9_vectors()[9].bytes;
  stream.insert(stream.end(), second.begin(), second.end() - 5);
  const ParseRun r = parse_all(stream);
  ASSERT_EQ(r.frames.size(), 1U);
  ASSERT_EQ(r.problems.size(), 1U);
  EXPECT_EQ(r.problems[0].kind, StreamProblem::Kind::TruncatedTail);
  EXPECT_EQ(r.problems[0].offset, 28U);
  EXPECT_EQ(r.problems[0].length, second.size() - 5);
  expect_counters_add_up(r);
}

TEST(MavlinkStreamParser, SeqGapsCountLostFramesPerSource) {
  std::vector<std::uint8_t> stream;
  Attitude a;
  for (std::uint8_t seq : {0, 1, 4, 5}) {  // 2 lost from 1/1
    FrameHeader h;
    h.seq = seq;
    h.sysid = 1;
    h.compid = 1;
    append_encoded(stream, a, h);
  }
  for (std::uint8_t seq : {250, 255, 0}) {  // 4 lost from 255/190, across the wrap
    FrameHeader h;
    h.seq = seq;
    append_encoded(stream, Heartbeat{}, h);
  }
  EXPECT_EQ(parse_all(stream).stats.seq_lost, 6U);
}

// Every offset of the §1.9 stream, several kinds of damage: every frame that does not hold the
// damaged byte comes out intact at its offset; the damaged one is lost (or, if the damage made its
// id unknown, comes out unchecked); counters add up.
TEST(MavlinkStreamParser, ResyncAfterCorruptionAtEveryOffsetKeepsEveryUntouchedFrame) {
  const auto clean = vector_stream();
  const auto frames = clean_frames();
  const std::vector<std::pair<const char*, std::uint8_t (*)(std::uint8_t)>> damages = {
      {"xor 0x01", [](std::uint8_t b) { return static_cast<std::uint8_t>(b ^ 0x01); }},
      {"xor 0xff", [](std::uint8_t b) { return static_cast<std::uint8_t>(b ^ 0xFF); }},
      {"= 0xfd", [](std::uint8_t) { return std::uint8_t{0xFD}; }},
      {"= 0xfe", [](std::uint8_t) { return std::uint8_t{0xFE}; }},
      {"= 0x00", [](std::uint8_t) { return std::uint8_t{0x00}; }},
  };
  for (const auto& [name, damage] : damages) {
    for (std::size_t i = 0; i < clean.size(); ++i) {
      auto stream = clean;
      stream[i] = damage(stream[i]);
      if (stream[i] == clean[i]) continue;
      std::size_t hit = 0;
      while (!(frames[hit].offset <= i && i < frames[hit].offset + frames[hit].bytes.size())) ++hit;
      for (std::size_t chunk : {0, 1}) {
        const ParseRun r = parse_all(stream, chunk);
        std::vector<Delivered> checked;
        for (const auto& f : r.frames) {
          if (f.crc_checked) {
            checked.push_back(f);
          } else {
            // An unchecked frame may only come from the damaged frame's bytes.
            EXPECT_GE(f.offset, frames[hit].offset) << name << " @ " << i;
            EXPECT_LT(f.offset, frames[hit].offset + frames[hit].bytes.size()) << name << " @ " << i;
          }
        }
        std::vector<Delivered> expected = frames;
        expected.erase(expected.begin() + static_cast<std::ptrdiff_t>(hit));
        EXPECT_EQ(checked, expected) << name << " @ " << i << " chunk " << chunk;
        expect_counters_add_up(r);
        for (const auto& p : r.problems) {  // damage stays inside the damaged frame
          EXPECT_GE(p.offset, frames[hit].offset) << name << " @ " << i;
          EXPECT_LE(p.offset + p.length, frames[hit].offset + frames[hit].bytes.size()) << name << " @ " << i;
        }
      }
    }
  }
}

TEST(MavlinkStreamParser, RandomGarbageNeverHidesFramesAroundIt) {
  // Deterministic pseudo-random garbage between the vectors.
  std::uint32_t state = 12345;
  auto rnd = [&] {
    state = state * 1103515245U + 12345U;
    return static_cast<std::uint8_t>(state >> 16);
  };
  std::vector<std::uint8_t> stream;
  std::vector<std::uint64_t> offsets;
  for (int round = 0; round < 20; ++round) {
    for (const auto& v : section_1_9_vectors()) {
      const int n = rnd() % 40;
      for (int k = 0; k < n; ++k) stream.push_back(rnd() % 4 == 0 ? kMagicV2 : rnd());
      offsets.push_back(stream.size());
      stream.insert(stream.end(), v.bytes.begin(), v.bytes.end());
    }
  }
  const ParseRun r = parse_all(stream, 17);
  std::vector<std::uint64_t> checked;
  for (const auto& f : r.frames) {
    if (f.crc_checked) checked.push_back(f.offset);
  }
  EXPECT_EQ(checked, offsets);
  expect_counters_add_up(r);
}

TEST(MavlinkStreamParser, ResetStartsOver) {
  StreamParser parser;
  const auto stream = vector_stream();
  parser.feed(std::span(stream).first(10));
  parser.reset();
  parser.feed(stream);
  parser.finish();
  int frames = 0;
  while (auto e = parser.next()) frames += e->frame ? 1 : 0;
  EXPECT_EQ(frames, 14);
  EXPECT_EQ(parser.stats().bytes_in, stream.size());
}

}  // namespace
}  // namespace pipescan::io::mavlink
