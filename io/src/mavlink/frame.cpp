#include "pipescan/io/mavlink/frame.h"

#include <stdexcept>
#include <string>

#include "pipescan/io/mavlink/crc.h"

namespace pipescan::io::mavlink {

bool is_magic(std::uint8_t byte) { return byte == kMagicV1 || byte == kMagicV2; }

std::size_t trimmed_length(std::span<const std::uint8_t> payload) {
  std::size_t n = payload.size();
  while (n > 1 && payload[n - 1] == 0) --n;
  return payload.empty() ? 0 : n;
}

std::uint16_t frame_crc(std::span<const std::uint8_t> header_after_magic,
                        std::span<const std::uint8_t> payload, std::uint8_t crc_extra) {
  std::uint16_t crc = crc_accumulate(header_after_magic, kCrcInit);
  crc = crc_accumulate(payload, crc);
  return crc_accumulate(crc_extra, crc);
}

void append_frame(std::vector<std::uint8_t>& out, const FrameHeader& header, std::uint32_t msgid,
                  std::uint8_t crc_extra, std::span<const std::uint8_t> payload, std::size_t base_length) {
  if (payload.size() > kMaxPayloadSize) {
    throw std::invalid_argument("mavlink::append_frame: payload of " + std::to_string(payload.size()) +
                                " bytes exceeds 255");
  }
  if (base_length > payload.size()) {
    throw std::invalid_argument("mavlink::append_frame: base_length exceeds the payload");
  }
  const std::size_t start = out.size();
  if (header.version == Version::V1) {
    if (msgid > 0xFF) {
      throw std::invalid_argument("mavlink::append_frame: msgid " + std::to_string(msgid) +
                                  " does not fit a v1 frame");
    }
    if (header.signature) throw std::invalid_argument("mavlink::append_frame: v1 frames cannot be signed");
    const auto sent = payload.first(base_length);
    out.insert(out.end(), {kMagicV1, static_cast<std::uint8_t>(sent.size()), header.seq, header.sysid,
                           header.compid, static_cast<std::uint8_t>(msgid)});
    out.insert(out.end(), sent.begin(), sent.end());
    const std::uint16_t crc = frame_crc({out.data() + start + 1, kHeaderSizeV1 - 1}, sent, crc_extra);
    out.push_back(static_cast<std::uint8_t>(crc & 0xFF));
    out.push_back(static_cast<std::uint8_t>(crc >> 8));
    return;
  }
  if (msgid > 0xFFFFFF) {
    throw std::invalid_argument("mavlink::append_frame: msgid " + std::to_string(msgid) + " exceeds 24 bits");
  }
  const auto sent = payload.first(trimmed_length(payload));
  const std::uint8_t incompat = header.signature ? kIncompatSigned : 0;
  out.insert(out.end(),
             {kMagicV2, static_cast<std::uint8_t>(sent.size()), incompat, header.compat_flags, header.seq,
              header.sysid, header.compid, static_cast<std::uint8_t>(msgid & 0xFF),
              static_cast<std::uint8_t>((msgid >> 8) & 0xFF), static_cast<std::uint8_t>(msgid >> 16)});
  out.insert(out.end(), sent.begin(), sent.end());
  const std::uint16_t crc = frame_crc({out.data() + start + 1, kHeaderSizeV2 - 1}, sent, crc_extra);
  out.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  out.push_back(static_cast<std::uint8_t>(crc >> 8));
  if (header.signature) out.insert(out.end(), header.signature->begin(), header.signature->end());
}

}  // namespace pipescan::io::mavlink
