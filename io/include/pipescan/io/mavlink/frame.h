#pragma once
// MAVLink frames (live-control.md §1.1-1.5), little-endian:
//   v1: FE len seq sysid compid msgid(8) payload crc(2);  v2: FD len incompat compat seq sysid compid
//   msgid(24) payload crc(2) [signature(13)]. v1 carries the full base payload; v2 drops trailing zero
// bytes (never below one) and receivers zero-extend. Signed v2 frames (incompat 0x01) are passed over,
// never verified (no key; ArduSub accepts unsigned frames). Pure, thread-safe; append_frame throws
// std::invalid_argument on a caller's mistake.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace pipescan::io::mavlink {

inline constexpr std::uint8_t kMagicV1 = 0xFE;
inline constexpr std::uint8_t kMagicV2 = 0xFD;
inline constexpr std::size_t kHeaderSizeV1 = 6;   // magic included
inline constexpr std::size_t kHeaderSizeV2 = 10;  // magic included
inline constexpr std::size_t kChecksumSize = 2;
inline constexpr std::size_t kSignatureSize = 13;  // link_id, 48-bit timestamp, 48-bit signature
inline constexpr std::uint8_t kIncompatSigned = 0x01;
// Incompat bits this side understands; a frame with any other bit set must be dropped (§1.1).
inline constexpr std::uint8_t kSupportedIncompatFlags = kIncompatSigned;
inline constexpr std::size_t kMaxPayloadSize = 255;
inline constexpr std::size_t kMaxFrameSize =
    kHeaderSizeV2 + kMaxPayloadSize + kChecksumSize + kSignatureSize;  // 280

enum class Version : std::uint8_t { V1 = 1, V2 = 2 };

bool is_magic(std::uint8_t byte);

// A frame found in a byte stream or a file; the spans borrow the parser's or reader's buffer.
struct FrameView {
  Version version = Version::V2;
  std::uint8_t incompat_flags = 0;  // 0 for v1
  std::uint8_t compat_flags = 0;    // 0 for v1
  std::uint8_t seq = 0;
  std::uint8_t sysid = 0;
  std::uint8_t compid = 0;
  std::uint32_t msgid = 0;
  std::span<const std::uint8_t> payload;    // as sent: a v2 payload may be trimmed
  std::span<const std::uint8_t> signature;  // 13 bytes when signed, else empty; never verified
  std::uint16_t checksum = 0;               // as in the frame
  // True when the CRC was checked with the message's CRC_EXTRA; false for an id this side does
  // not know (its CRC cannot be checked, see stream_parser.h).
  bool crc_checked = false;
  std::uint64_t offset = 0;             // stream or file offset of the magic byte
  std::span<const std::uint8_t> bytes;  // the whole frame, magic to signature

  bool is_signed() const { return (incompat_flags & kIncompatSigned) != 0; }
  std::size_t size() const { return bytes.size(); }
};

// How to frame an outgoing message.
struct FrameHeader {
  Version version = Version::V2;  // v2 for sending: v1 cannot carry extension fields
  std::uint8_t seq = 0;
  std::uint8_t sysid = 255;       // ArduSub accepts MANUAL_CONTROL only from SYSID_MYGCS (255)
  std::uint8_t compid = 190;      // MAV_COMP_ID_MISSIONPLANNER, what GCSs use
  std::uint8_t compat_flags = 0;  // v2 only; the C library always sends 0
  // v2 only: appended as given with incompat bit 0x01 set. pipescan computes no signature (it
  // holds no key); this exists to record or replay signed frames and to test their handling.
  std::optional<std::array<std::uint8_t, kSignatureSize>> signature;
};

// Length of payload after v2 trimming: trailing zero bytes dropped, at least 1.
std::size_t trimmed_length(std::span<const std::uint8_t> payload);

// Bytes covered by the CRC before CRC_EXTRA: header after the magic, then the payload as sent.
std::uint16_t frame_crc(std::span<const std::uint8_t> header_after_magic,
                        std::span<const std::uint8_t> payload, std::uint8_t crc_extra);

// Appends one frame. payload is the message's full serialized payload (base fields, then
// extensions); the first base_length bytes are the base part. v1 sends exactly the base part; v2
// sends the whole payload trimmed of trailing zeros.
void append_frame(std::vector<std::uint8_t>& out, const FrameHeader& header, std::uint32_t msgid,
                  std::uint8_t crc_extra, std::span<const std::uint8_t> payload, std::size_t base_length);

}  // namespace pipescan::io::mavlink
