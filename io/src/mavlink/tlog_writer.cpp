#include "pipescan/io/mavlink/tlog_writer.h"

#include <fstream>

namespace pipescan::io::mavlink {

struct TlogWriter::Impl {
  std::filesystem::path file;
  std::ofstream out;
  std::vector<std::uint8_t> scratch;
  std::uint64_t records = 0;
  std::uint64_t offset = 0;
};

TlogWriter::TlogWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
TlogWriter::TlogWriter(TlogWriter&&) noexcept = default;
TlogWriter& TlogWriter::operator=(TlogWriter&&) noexcept = default;
TlogWriter::~TlogWriter() {
  if (impl_ && impl_->out.is_open()) impl_->out.close();
}

Result<TlogWriter> TlogWriter::create(const std::filesystem::path& file) {
  auto impl = std::make_unique<Impl>();
  impl->file = file;
  impl->out.open(file, std::ios::binary | std::ios::trunc);
  if (!impl->out)
    return tl::unexpected(IoError{file, 0, std::nullopt, "tlog.create", "cannot create the file"});
  impl->scratch.reserve(kTlogRecordMax);
  return TlogWriter(std::move(impl));
}

Result<void> TlogWriter::write_frame(std::uint64_t timestamp_us, std::span<const std::uint8_t> frame) {
  Impl& s = *impl_;
  s.scratch.clear();
  append_tlog_record(s.scratch, timestamp_us, frame);
  s.out.write(reinterpret_cast<const char*>(s.scratch.data()),
              static_cast<std::streamsize>(s.scratch.size()));
  if (!s.out) return tl::unexpected(IoError{s.file, s.offset, s.records, "tlog.write", "write failed"});
  s.offset += s.scratch.size();
  s.records++;
  return {};
}

Result<void> TlogWriter::write(std::uint64_t timestamp_us, const Message& message,
                               const FrameHeader& header) {
  std::vector<std::uint8_t> frame;
  frame.reserve(kMaxFrameSize);
  append_encoded(frame, message, header);
  return write_frame(timestamp_us, frame);
}

Result<void> TlogWriter::close() {
  Impl& s = *impl_;
  if (!s.out.is_open()) return {};
  s.out.flush();
  const bool ok = static_cast<bool>(s.out);
  s.out.close();
  if (!ok || !s.out)
    return tl::unexpected(IoError{s.file, s.offset, std::nullopt, "tlog.close", "flush failed"});
  return {};
}

std::uint64_t TlogWriter::records_written() const { return impl_->records; }

}  // namespace pipescan::io::mavlink
