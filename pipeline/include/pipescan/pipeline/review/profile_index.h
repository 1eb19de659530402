#pragma once
// A Ping360 log's profiles without holding them: an index of where each usable profile's record
// starts (ping_index = position, as io/labels counts), built a chunk at a time so a viewer shows
// the first turn before the whole file is read; profiles decoded on demand from their record
// (ProfileSource) through a small LRU cache. Damage met while indexing is kept with its offset.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <list>
#include <memory>
#include <optional>
#include <unordered_map>
#include <vector>

#include "pipescan/core/sonar/sonar_profile.h"
#include "pipescan/io/io_error.h"
#include "pipescan/io/ping_protocol/ping360_units.h"

namespace pipescan::io::pingviewer {
class LogReader;
}

namespace pipescan::pipeline {

struct ProfileEntry {
  double t_s = 0.0;                 // the log's elapsed time (the timeline's clock for its Ping360 log)
  std::uint16_t angle_grad = 0;     // head angle, device gradians
  std::uint16_t samples = 0;        // number of samples
  std::uint64_t record_offset = 0;  // first byte of the record holding the frame's first byte
  std::uint64_t frame_offset = 0;   // the frame's first byte
};

// Reads a log front to back, a chunk of entries at a time. Not thread-safe; one per worker.
class ProfileIndexer {
 public:
  static io::Result<ProfileIndexer> open(const std::filesystem::path& log);
  ProfileIndexer(ProfileIndexer&&) noexcept;
  ProfileIndexer& operator=(ProfileIndexer&&) noexcept;
  ~ProfileIndexer();
  // Up to max_entries more entries (fewer at the end); problems met on the way go to *problems.
  std::vector<ProfileEntry> next_chunk(std::size_t max_entries, std::vector<io::IoError>* problems);
  bool done() const { return done_; }
  double fraction_read() const;  // of the file's bytes

 private:
  explicit ProfileIndexer(std::unique_ptr<io::pingviewer::LogReader> reader);
  std::unique_ptr<io::pingviewer::LogReader> reader_;
  bool done_ = false;
};

// The entries so far, in file order (times may step back where the log's clock does).
class ProfileIndex {
 public:
  void append(const std::vector<ProfileEntry>& chunk);
  const std::vector<ProfileEntry>& entries() const { return entries_; }
  std::size_t size() const { return entries_.size(); }
  // The last profile at or before t_s (the first one before it); nullopt when empty.
  std::optional<std::size_t> at_time(double t_s) const;
  // Profiles back from `last` that make one head turn (or the sector swept once): [first, last].
  std::size_t turn_start(std::size_t last) const;
  // The same forward from `first`: the last profile of the turn it starts.
  std::size_t turn_end(std::size_t first) const;
  double max_t_s() const { return running_max_t_s_.empty() ? 0.0 : running_max_t_s_.back(); }

 private:
  std::size_t walk_turn(std::size_t from, int step) const;
  std::vector<ProfileEntry> entries_;
  std::vector<double> running_max_t_s_;  // for at_time on a clock that steps back
};

// One decoded profile, owning its samples.
struct DecodedProfile {
  std::vector<std::uint8_t> samples;
  core::SonarProfile meta;  // intensity left empty: view() points it at samples
  std::uint16_t angle_grad = 0;
  core::SonarProfile view() const;
};

// Decodes entries from the file on demand, keeping the last `cache_profiles` decoded. Not thread-safe.
class ProfileSource {
 public:
  ProfileSource(std::filesystem::path log, double speed_of_sound_m_s, std::size_t cache_profiles = 2048);
  // The profile of an entry of this log's index; an error names the file and the record's offset.
  io::Result<std::shared_ptr<const DecodedProfile>> read(std::size_t ping_index, const ProfileEntry& entry);
  std::size_t cached() const { return cache_.size(); }

 private:
  io::Result<DecodedProfile> decode(const ProfileEntry& entry) const;
  std::filesystem::path log_;
  double speed_of_sound_m_s_;
  std::size_t capacity_;
  std::list<std::size_t> order_;  // most recent first
  struct Slot {
    std::shared_ptr<const DecodedProfile> profile;
    std::list<std::size_t>::iterator position;
  };
  std::unordered_map<std::size_t, Slot> cache_;
};

}  // namespace pipescan::pipeline
