#include "pipescan/pipeline/review/profile_index.h"

#include <algorithm>
#include <cmath>
#include <fstream>

#include "pipescan/io/pingviewer/log_reader.h"

namespace pipescan::pipeline {
namespace {

// The first window read at a record for its frame, and the largest: a frame spans few records,
// each at most LogReaderOptions::max_record_size.
constexpr std::size_t kFirstWindowBytes = 16 * 1024;
constexpr std::size_t kLastWindowBytes = 1 << 20;
constexpr double kGradPerTurn = io::ping::kPing360GradPerTurn;
// A pause longer than this between pings ends a turn (a stopped head, a paused log).
constexpr double kTurnMaxGap_s = 5.0;
constexpr double kMinStepGrad = 1.0;  // the Ping360's finest step

// Head travel from a to b, the short way round (gradians, signed).
double step_grad(double a, double b) {
  double d = std::fmod(b - a, kGradPerTurn);
  if (d > kGradPerTurn / 2) d -= kGradPerTurn;
  if (d < -kGradPerTurn / 2) d += kGradPerTurn;
  return d;
}

}  // namespace

ProfileIndexer::ProfileIndexer(std::unique_ptr<io::pingviewer::LogReader> reader)
    : reader_(std::move(reader)) {}
ProfileIndexer::ProfileIndexer(ProfileIndexer&&) noexcept = default;
ProfileIndexer& ProfileIndexer::operator=(ProfileIndexer&&) noexcept = default;
ProfileIndexer::~ProfileIndexer() = default;

io::Result<ProfileIndexer> ProfileIndexer::open(const std::filesystem::path& log) {
  auto reader = io::pingviewer::LogReader::open(log);
  if (!reader) return tl::unexpected(reader.error());
  return ProfileIndexer(std::move(*reader));
}

std::vector<ProfileEntry> ProfileIndexer::next_chunk(std::size_t max_entries,
                                                     std::vector<io::IoError>* problems) {
  std::vector<ProfileEntry> chunk;
  while (!done_ && chunk.size() < max_entries) {
    auto item = reader_->next();
    if (!item) {
      done_ = true;
      break;
    }
    if (!*item) {
      if (problems) problems->push_back(item->error());
      continue;
    }
    const io::pingviewer::LogMessage& m = **item;
    const auto ping = io::ping::ping360_ping(m.message, m.t_s);
    if (!ping) continue;
    chunk.push_back({m.t_s, ping->angle_grad, ping->number_of_samples, m.record_offset, m.file_offset});
  }
  return chunk;
}

double ProfileIndexer::fraction_read() const {
  const auto& s = reader_->stats();
  if (done_ || s.file_size == 0) return 1.0;
  const double read = static_cast<double>(s.header_bytes + s.framing_bytes + s.stream_bytes + s.unread_bytes);
  return std::min(1.0, read / static_cast<double>(s.file_size));
}

void ProfileIndex::append(const std::vector<ProfileEntry>& chunk) {
  for (const ProfileEntry& e : chunk) {
    const double before = running_max_t_s_.empty() ? e.t_s : running_max_t_s_.back();
    entries_.push_back(e);
    running_max_t_s_.push_back(std::max(before, e.t_s));
  }
}

std::optional<std::size_t> ProfileIndex::at_time(double t_s) const {
  if (entries_.empty()) return std::nullopt;
  const auto it = std::upper_bound(running_max_t_s_.begin(), running_max_t_s_.end(), t_s);
  if (it == running_max_t_s_.begin()) return 0;
  return static_cast<std::size_t>(it - running_max_t_s_.begin()) - 1;
}

// Walks from `from` one profile at a time (step -1 or +1) while the head sweeps on the same way,
// less than a turn from where it started.
std::size_t ProfileIndex::walk_turn(std::size_t from, int step) const {
  double travel = 0.0;
  double direction = 0.0;
  std::size_t at = from;
  while (step < 0 ? at > 0 : at + 1 < entries_.size()) {
    const std::size_t next = step < 0 ? at - 1 : at + 1;
    const ProfileEntry& a = entries_[std::min(at, next)];
    const ProfileEntry& b = entries_[std::max(at, next)];
    const double d = step_grad(a.angle_grad, b.angle_grad);
    if (std::abs(b.t_s - a.t_s) > kTurnMaxGap_s) break;
    if (d != 0.0 && direction != 0.0 && (d > 0) != (direction > 0)) break;  // a sector's end
    if (d != 0.0) direction = d;
    // A head that pings without moving counts a grad a ping, so a parked head ends a "turn" too.
    const double moved = std::max(std::abs(d), kMinStepGrad);
    if (travel + moved >= kGradPerTurn) break;
    travel += moved;
    at = next;
  }
  return at;
}

std::size_t ProfileIndex::turn_start(std::size_t last) const { return walk_turn(last, -1); }
std::size_t ProfileIndex::turn_end(std::size_t first) const { return walk_turn(first, +1); }

core::SonarProfile DecodedProfile::view() const {
  core::SonarProfile p = meta;
  p.intensity = samples;
  return p;
}

ProfileSource::ProfileSource(std::filesystem::path log, double speed_of_sound_m_s, std::size_t cache_profiles)
    : log_(std::move(log)),
      speed_of_sound_m_s_(speed_of_sound_m_s),
      capacity_(std::max<std::size_t>(1, cache_profiles)) {}

io::Result<std::shared_ptr<const DecodedProfile>> ProfileSource::read(std::size_t ping_index,
                                                                      const ProfileEntry& entry) {
  if (auto it = cache_.find(ping_index); it != cache_.end()) {
    order_.splice(order_.begin(), order_, it->second.position);
    return it->second.profile;
  }
  auto decoded = decode(entry);
  if (!decoded) return tl::unexpected(decoded.error());
  auto profile = std::make_shared<const DecodedProfile>(std::move(*decoded));
  if (cache_.size() >= capacity_) {
    cache_.erase(order_.back());
    order_.pop_back();
  }
  order_.push_front(ping_index);
  cache_[ping_index] = Slot{profile, order_.begin()};
  return profile;
}

io::Result<DecodedProfile> ProfileSource::decode(const ProfileEntry& entry) const {
  std::ifstream in(log_, std::ios::binary);
  if (!in) return tl::unexpected(io::file_error(log_, "open", "cannot open the log"));
  const std::uint64_t within = entry.frame_offset - entry.record_offset;
  for (std::size_t window = kFirstWindowBytes; window <= kLastWindowBytes; window *= 4) {
    std::vector<std::uint8_t> bytes(window);
    in.clear();
    in.seekg(static_cast<std::streamoff>(entry.record_offset));
    in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(window));
    bytes.resize(static_cast<std::size_t>(in.gcount()));
    auto reader = io::pingviewer::LogReader::open_memory(bytes, log_);
    if (!reader) return tl::unexpected(reader.error());
    while (auto item = (*reader)->next()) {
      if (!*item || (*item)->file_offset != within) continue;
      const auto ping = io::ping::ping360_ping((*item)->message, entry.t_s, speed_of_sound_m_s_);
      if (!ping) break;
      DecodedProfile d;
      d.samples.assign(ping->profile.intensity.begin(), ping->profile.intensity.end());
      d.meta = ping->profile;
      d.meta.intensity = {};
      d.angle_grad = ping->angle_grad;
      return d;
    }
    if (bytes.size() < window) break;  // the file ended inside the window
  }
  io::IoError e{log_, entry.frame_offset, std::nullopt, "ping360.profile",
                "the indexed profile is not at its offset (the file changed since it was indexed?)"};
  return tl::unexpected(e);
}

}  // namespace pipescan::pipeline
