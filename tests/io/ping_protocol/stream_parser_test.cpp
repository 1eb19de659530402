// The streaming Ping protocol parser: frames split across chunks, resynchronisation after damage
// at every offset, bad lengths, garbage, truncated tails, false 'B''R' inside payloads, and stats
// that add up (bytes_in = bytes of delivered frames + bytes skipped).
#include "pipescan/io/ping_protocol/stream_parser.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "pipescan/io/ping_protocol/frame.h"

namespace pipescan::io::ping {
namespace {

using Bytes = std::vector<std::uint8_t>;

struct Delivered {
  std::uint16_t id = 0;
  std::uint64_t offset = 0;
  Bytes payload;
  bool operator==(const Delivered&) const = default;
};

struct Parsed {
  std::vector<Delivered> frames;
  std::vector<StreamProblem> problems;
  StreamParserStats stats;
  std::uint64_t frame_bytes = 0;
};

void drain(StreamParser& parser, Parsed& out) {
  for (int guard = 0; guard < 1'000'000; ++guard) {
    auto event = parser.next();
    if (!event) return;
    ASSERT_NE(event->frame.has_value(), event->problem.has_value()) << "an event is a frame or a problem";
    if (event->frame) {
      const FrameView& f = *event->frame;
      out.frames.push_back({f.message_id, f.offset, Bytes(f.payload.begin(), f.payload.end())});
      out.frame_bytes += f.size();
    } else {
      out.problems.push_back(*event->problem);
    }
  }
  FAIL() << "next() never returned nullopt";
}

// Feeds bytes in chunks of the given sizes (cycled), draining after each, then finishes.
Parsed parse(const Bytes& bytes, std::vector<std::size_t> chunks = {1 << 20}, StreamParserOptions options = {}) {
  StreamParser parser(options);
  Parsed out;
  std::size_t pos = 0;
  for (std::size_t i = 0; pos < bytes.size(); ++i) {
    const std::size_t n = std::min(chunks[i % chunks.size()], bytes.size() - pos);
    parser.feed(std::span<const std::uint8_t>(bytes).subspan(pos, n));
    pos += n;
    drain(parser, out);
  }
  parser.finish();
  drain(parser, out);
  out.stats = parser.stats();
  return out;
}

void expect_stats_add_up(const Parsed& p, std::size_t stream_size) {
  EXPECT_EQ(p.stats.bytes_in, stream_size);
  EXPECT_EQ(p.stats.frames, p.frames.size());
  EXPECT_EQ(p.stats.bytes_in, p.frame_bytes + p.stats.bytes_skipped);
  std::uint64_t problem_bytes = 0;
  for (const auto& problem : p.problems) problem_bytes += problem.length;
  EXPECT_EQ(problem_bytes, p.stats.bytes_skipped);
}

struct TestStream {
  Bytes bytes;
  std::vector<Delivered> frames;  // what a parser must deliver
};

void add_frame(TestStream& s, std::uint16_t id, const Bytes& payload, std::uint8_t src = 2) {
  s.frames.push_back({id, s.bytes.size(), payload});
  append_frame(s.bytes, id, payload, src);
}

// Five frames of different ids and sizes, one with a false 'B''R' + length inside its payload.
TestStream five_frames() {
  TestStream s;
  add_frame(s, 4, {2, 67, 3, 1, 1, 0});
  Bytes ping(14 + 40);
  for (std::size_t i = 0; i < ping.size(); ++i) ping[i] = static_cast<std::uint8_t>(i * 37 + 11);
  add_frame(s, 2300, ping);
  add_frame(s, 3, {'B', 'R', 0x05, 0x00, 'x', 'y', 'z'});  // a false frame start inside a payload
  add_frame(s, 2903, {});
  add_frame(s, 1, {0xFC, 0x08});
  return s;
}

TEST(StreamParser, DeliversFramesWithOffsetsAndDeviceIds) {
  const TestStream s = five_frames();
  const Parsed p = parse(s.bytes);
  EXPECT_EQ(p.frames, s.frames);
  EXPECT_TRUE(p.problems.empty());
  expect_stats_add_up(p, s.bytes.size());
  EXPECT_EQ(p.stats.bytes_skipped, 0u);

  StreamParser parser;
  parser.feed(s.bytes);
  auto event = parser.next();
  ASSERT_TRUE(event && event->frame);
  EXPECT_EQ(event->frame->src_device_id, 2);
  EXPECT_EQ(event->frame->dst_device_id, 0);
  EXPECT_EQ(event->frame->size(), 16u);
}

TEST(StreamParser, FramesSplitAcrossTwoChunksAtEverySplitPoint) {
  const TestStream s = five_frames();
  for (std::size_t split = 0; split <= s.bytes.size(); ++split) {
    SCOPED_TRACE("split at " + std::to_string(split));
    const Parsed p = parse(s.bytes, {split == 0 ? s.bytes.size() : split, s.bytes.size()});
    EXPECT_EQ(p.frames, s.frames);
    EXPECT_TRUE(p.problems.empty());
    expect_stats_add_up(p, s.bytes.size());
  }
}

TEST(StreamParser, ByteAtATimeAndIrregularChunks) {
  const TestStream s = five_frames();
  for (const auto& chunks : std::vector<std::vector<std::size_t>>{{1}, {2}, {3, 1, 7}, {9}, {64, 1}}) {
    const Parsed p = parse(s.bytes, chunks);
    EXPECT_EQ(p.frames, s.frames);
    EXPECT_TRUE(p.problems.empty());
  }
}

TEST(StreamParser, EmptyStreamAndEmptyFeeds) {
  StreamParser parser;
  parser.feed({});
  EXPECT_FALSE(parser.next());
  parser.finish();
  EXPECT_FALSE(parser.next());
  EXPECT_EQ(parser.stats().bytes_in, 0u);
}

// For every byte of the five-frame stream and a few damage patterns: the damaged frame is reported
// once, at its offset, with its length, and every other frame is still delivered.
TEST(StreamParser, ResynchronisesAfterCorruptionAtEveryOffset) {
  const TestStream s = five_frames();
  for (std::size_t at = 0; at < s.bytes.size(); ++at) {
    std::size_t hit = 0;
    while (!(s.frames[hit].offset <= at && at < s.frames[hit].offset + s.frames[hit].payload.size() + kFrameOverhead)) {
      ++hit;
    }
    const std::uint64_t hit_size = s.frames[hit].payload.size() + kFrameOverhead;
    for (std::uint8_t mask : {std::uint8_t{0x01}, std::uint8_t{0x80}, std::uint8_t{0xFF}}) {
      for (const auto& chunks : std::vector<std::vector<std::size_t>>{{1 << 20}, {7}}) {
        SCOPED_TRACE("byte " + std::to_string(at) + " ^ " + std::to_string(mask) + ", chunk " +
                     std::to_string(chunks[0]));
        Bytes damaged = s.bytes;
        damaged[at] ^= mask;
        const Parsed p = parse(damaged, chunks);
        std::vector<Delivered> expected = s.frames;
        expected.erase(expected.begin() + static_cast<std::ptrdiff_t>(hit));
        EXPECT_EQ(p.frames, expected);
        ASSERT_EQ(p.problems.size(), 1u);
        EXPECT_EQ(p.problems[0].offset, s.frames[hit].offset);
        EXPECT_EQ(p.problems[0].length, hit_size);
        const std::size_t in_frame = at - s.frames[hit].offset;
        if (in_frame < 2) {
          // No frame start left: garbage, unless the rescan meets frame 2's false 'B''R' first,
          // which then names the region (a failed candidate).
          EXPECT_EQ(p.problems[0].kind, hit == 2 ? StreamProblem::Kind::Checksum : StreamProblem::Kind::Garbage);
        } else if (in_frame >= 4) {
          // Not the length word: the candidate is complete and its sum is off by the change.
          EXPECT_EQ(p.problems[0].kind, StreamProblem::Kind::Checksum);
          EXPECT_GE(p.stats.checksum_failures, 1u);
        }
        expect_stats_add_up(p, damaged.size());
      }
    }
  }
}

TEST(StreamParser, TwoAdjacentDamagedFramesAreOneRegion) {
  const TestStream s = five_frames();
  Bytes damaged = s.bytes;
  damaged[s.frames[1].offset + 20] ^= 0x10;
  damaged[s.frames[2].offset + 9] ^= 0x10;
  const Parsed p = parse(damaged);
  EXPECT_EQ(p.frames, (std::vector<Delivered>{s.frames[0], s.frames[3], s.frames[4]}));
  ASSERT_EQ(p.problems.size(), 1u);
  EXPECT_EQ(p.problems[0].kind, StreamProblem::Kind::Checksum);
  EXPECT_EQ(p.problems[0].offset, s.frames[1].offset);
  EXPECT_EQ(p.problems[0].length, s.frames[3].offset - s.frames[1].offset);
  expect_stats_add_up(p, damaged.size());
}

TEST(StreamParser, ImpossibleLengthIsRejectedAndTheNextFrameKept) {
  TestStream s;
  add_frame(s, 1, {0x01, 0x00});
  const std::uint64_t bad_at = s.bytes.size();
  Bytes bad = {0x42, 0x52, 0xFF, 0xFF, 0xFC, 0x08, 0x02, 0x00, 1, 2, 3};  // payload_length 65535 > 10230
  s.bytes.insert(s.bytes.end(), bad.begin(), bad.end());
  const std::uint64_t good_at = s.bytes.size();
  add_frame(s, 4, {2, 67, 3, 1, 1, 0});
  const Parsed p = parse(s.bytes);
  ASSERT_EQ(p.frames.size(), 2u);
  EXPECT_EQ(p.frames[1].offset, good_at);
  ASSERT_EQ(p.problems.size(), 1u);
  EXPECT_EQ(p.problems[0].kind, StreamProblem::Kind::Length);
  EXPECT_EQ(p.problems[0].offset, bad_at);
  EXPECT_EQ(p.problems[0].length, bad.size());
  EXPECT_NE(p.problems[0].what.find("65535"), std::string::npos) << p.problems[0].what;
  EXPECT_EQ(p.stats.length_failures, 1u);
  expect_stats_add_up(p, s.bytes.size());
}

TEST(StreamParser, MaxPayloadSizeOptionIsTheLengthLimit) {
  TestStream s;
  add_frame(s, 3, Bytes(100, 'a'));
  add_frame(s, 3, Bytes(10, 'b'));
  StreamParserOptions options;
  options.max_payload_size = 50;
  const Parsed p = parse(s.bytes, {1 << 20}, options);
  ASSERT_EQ(p.frames.size(), 1u);
  EXPECT_EQ(p.frames[0], s.frames[1]);
  ASSERT_EQ(p.problems.size(), 1u);
  EXPECT_EQ(p.problems[0].kind, StreamProblem::Kind::Length);
  EXPECT_EQ(p.problems[0].length, 110u);
  expect_stats_add_up(p, s.bytes.size());
}

TEST(StreamParser, GarbageBetweenFramesIsOneProblemPerRun) {
  TestStream s;
  add_frame(s, 1, {0x01, 0x00});
  const std::uint64_t g1 = s.bytes.size();
  const Bytes garbage1{0x00, 0x11, 'B', 0x22, 'B', 'B', 0x7F, 'R', 'R'};  // lone 'B's and 'R's
  s.bytes.insert(s.bytes.end(), garbage1.begin(), garbage1.end());
  add_frame(s, 4, {2, 67, 3, 1, 1, 0});
  const std::uint64_t g2 = s.bytes.size();
  Bytes garbage2(333);
  std::mt19937 rng(7);
  for (auto& b : garbage2) b = static_cast<std::uint8_t>(rng());
  garbage2[10] = 'B';
  garbage2[11] = 'R';  // a candidate header in the garbage
  s.bytes.insert(s.bytes.end(), garbage2.begin(), garbage2.end());
  add_frame(s, 2903, {});
  for (const auto& chunks : std::vector<std::vector<std::size_t>>{{1 << 20}, {1}, {5}}) {
    const Parsed p = parse(s.bytes, chunks);
    EXPECT_EQ(p.frames, s.frames);
    ASSERT_EQ(p.problems.size(), 2u);
    EXPECT_EQ(p.problems[0].offset, g1);
    EXPECT_EQ(p.problems[0].length, garbage1.size());
    EXPECT_EQ(p.problems[0].kind, StreamProblem::Kind::Garbage);
    EXPECT_EQ(p.problems[1].offset, g2);
    EXPECT_EQ(p.problems[1].length, garbage2.size());
    expect_stats_add_up(p, s.bytes.size());
  }
}

TEST(StreamParser, LeadingGarbageAndTrailingGarbage) {
  TestStream s;
  s.bytes = {'x', 'y', 'B'};
  add_frame(s, 1, {0x01, 0x00});
  s.bytes.insert(s.bytes.end(), {'B', 'R', 0x00});
  const Parsed p = parse(s.bytes);
  EXPECT_EQ(p.frames, s.frames);
  ASSERT_EQ(p.problems.size(), 2u);
  EXPECT_EQ(p.problems[0].offset, 0u);
  EXPECT_EQ(p.problems[0].length, 3u);
  EXPECT_EQ(p.problems[1].offset, s.bytes.size() - 3);
  EXPECT_EQ(p.problems[1].length, 3u);
  EXPECT_EQ(p.problems[1].kind, StreamProblem::Kind::TruncatedTail);
  expect_stats_add_up(p, s.bytes.size());
}

// A stream cut anywhere: every frame wholly before the cut comes out, and the cut frame is one
// problem from its start to the end of the stream.
TEST(StreamParser, TruncatedTailAtEveryOffset) {
  const TestStream s = five_frames();
  for (std::size_t cut = 0; cut <= s.bytes.size(); ++cut) {
    SCOPED_TRACE("cut at " + std::to_string(cut));
    const Bytes prefix(s.bytes.begin(), s.bytes.begin() + static_cast<std::ptrdiff_t>(cut));
    const Parsed p = parse(prefix, {5});
    std::vector<Delivered> expected;
    std::optional<std::uint64_t> cut_frame;
    for (const auto& f : s.frames) {
      if (f.offset + f.payload.size() + kFrameOverhead <= cut) {
        expected.push_back(f);
      } else if (f.offset < cut) {
        cut_frame = f.offset;
      }
    }
    EXPECT_EQ(p.frames, expected);
    if (cut_frame) {
      ASSERT_EQ(p.problems.size(), 1u);
      EXPECT_EQ(p.problems[0].offset, *cut_frame);
      EXPECT_EQ(p.problems[0].length, cut - *cut_frame);
      if (cut - *cut_frame >= 2) {
        EXPECT_EQ(p.problems[0].kind, StreamProblem::Kind::TruncatedTail);
      }
    } else {
      EXPECT_TRUE(p.problems.empty());
    }
    expect_stats_add_up(p, cut);
  }
}

TEST(StreamParser, UnfinishedStreamWaitsInsteadOfReporting) {
  const TestStream s = five_frames();
  StreamParser parser;
  parser.feed(std::span<const std::uint8_t>(s.bytes).first(s.bytes.size() - 1));
  Parsed p;
  drain(parser, p);
  EXPECT_EQ(p.frames.size(), 4u);
  EXPECT_TRUE(p.problems.empty());  // the last frame may still complete
  EXPECT_EQ(parser.oldest_pending_offset(), s.frames[4].offset);
  EXPECT_EQ(parser.stream_end(), s.bytes.size() - 1);
  parser.feed(std::span<const std::uint8_t>(s.bytes).last(1));
  drain(parser, p);
  EXPECT_EQ(p.frames, s.frames);
}

TEST(StreamParser, FalseFrameStartInsideAPayloadDoesNotSwallowTheNextFrame) {
  // The real frame's 'B' is damaged; the parser rescans its payload, meets 'B' 'R' with a claimed
  // length of 1000 (longer than what follows), and must still find the intact frame behind it.
  TestStream s;
  Bytes payload{'B', 'R', 0xE8, 0x03, 0x03, 0x00, 0, 0, 'p', 'q'};
  add_frame(s, 3, payload);
  add_frame(s, 4, {2, 67, 3, 1, 1, 0});
  add_frame(s, 1, {0x04, 0x00});
  Bytes damaged = s.bytes;
  damaged[0] = 'b';
  for (const auto& chunks : std::vector<std::vector<std::size_t>>{{1 << 20}, {1}, {4}}) {
    const Parsed p = parse(damaged, chunks);
    EXPECT_EQ(p.frames, (std::vector<Delivered>{s.frames[1], s.frames[2]}));
    ASSERT_EQ(p.problems.size(), 1u);
    EXPECT_EQ(p.problems[0].offset, 0u);
    EXPECT_EQ(p.problems[0].length, s.frames[1].offset);
    expect_stats_add_up(p, damaged.size());
  }
  // Undamaged, the outer frame wins: the false start is payload, not a frame.
  EXPECT_EQ(parse(s.bytes).frames, s.frames);
}

TEST(StreamParser, ResetStartsAFreshStream) {
  const TestStream s = five_frames();
  StreamParser parser;
  parser.feed(std::span<const std::uint8_t>(s.bytes).first(30));
  Parsed ignored;
  drain(parser, ignored);
  parser.reset();
  EXPECT_EQ(parser.stats().bytes_in, 0u);
  EXPECT_EQ(parser.stream_end(), 0u);
  Parsed p;
  parser.feed(s.bytes);
  parser.finish();
  drain(parser, p);
  EXPECT_EQ(p.frames, s.frames);
}

// Random streams of frames, garbage and damage (seeded): the stats always add up, every frame
// delivered is one that was written (no false frames), and, because the parser rescans from the
// byte after a failed 'B', every frame whose bytes were not touched is delivered.
TEST(StreamParser, RandomDamageKeepsEveryUntouchedFrame) {
  std::mt19937 rng(20240814);
  for (int trial = 0; trial < 200; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    TestStream s;
    std::vector<bool> touched;
    const int n = 5 + static_cast<int>(rng() % 20);
    for (int i = 0; i < n; ++i) {
      if (rng() % 4 == 0) {  // garbage, sometimes with a false frame start
        Bytes g(1 + rng() % 40);
        for (auto& b : g) b = static_cast<std::uint8_t>(rng());
        if (g.size() > 4 && rng() % 2) {
          g[0] = 'B';
          g[1] = 'R';
        }
        s.bytes.insert(s.bytes.end(), g.begin(), g.end());
      }
      Bytes payload(rng() % 300);
      for (auto& b : payload) b = static_cast<std::uint8_t>(rng() % 3 == 0 ? 'B' : rng());
      add_frame(s, static_cast<std::uint16_t>(rng() % 3000), payload);
    }
    touched.assign(s.frames.size(), false);
    Bytes damaged = s.bytes;
    const int flips = static_cast<int>(rng() % 4);
    for (int k = 0; k < flips; ++k) {
      const std::size_t at = rng() % damaged.size();
      damaged[at] ^= static_cast<std::uint8_t>(1 + rng() % 255);
      for (std::size_t f = 0; f < s.frames.size(); ++f) {
        if (s.frames[f].offset <= at && at < s.frames[f].offset + s.frames[f].payload.size() + kFrameOverhead) {
          touched[f] = true;
        }
      }
    }
    const Parsed p = parse(damaged, {1 + rng() % 2000});
    expect_stats_add_up(p, damaged.size());
    std::size_t next = 0;
    for (const auto& got : p.frames) {
      while (next < s.frames.size() && !(s.frames[next] == got)) {
        EXPECT_TRUE(touched[next]) << "untouched frame at " << s.frames[next].offset << " was lost";
        ++next;
      }
      ASSERT_LT(next, s.frames.size()) << "delivered a frame that was not written, at " << got.offset;
      ++next;
    }
    for (; next < s.frames.size(); ++next) EXPECT_TRUE(touched[next]) << "lost " << s.frames[next].offset;
  }
}

}  // namespace
}  // namespace pipescan::io::ping
