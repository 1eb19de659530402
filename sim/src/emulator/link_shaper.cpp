#include "pipescan/sim/emulator/link_shaper.h"

#include <algorithm>
#include <limits>

namespace pipescan::sim {

constexpr std::uint64_t kLinkStream = 57;
constexpr double kBitsPerByte = 10.0;  // 8N1: a start bit, eight data bits, a stop bit

LinkShaper::LinkShaper(const LinkOptions& options, std::uint64_t seed)
    : options_(options), rng_(seed, kLinkStream) {
  options_.min_datagram_bytes = std::max<std::size_t>(1, options_.min_datagram_bytes);
  options_.max_datagram_bytes = std::max(options_.min_datagram_bytes, options_.max_datagram_bytes);
}

void LinkShaper::push(double t_s, std::span<const std::uint8_t> message, const LinkFaults& faults) {
  double due = t_s + faults.delay_s + (faults.jitter_s > 0.0 ? rng_.uniform(0.0, faults.jitter_s) : 0.0);
  if (options_.byte_stream) due = std::max(due, last_due_s_);  // a serial stream never reorders
  if (options_.baud > 0.0) {
    due = std::max(due, line_free_s_) + kBitsPerByte * static_cast<double>(message.size()) / options_.baud;
    line_free_s_ = due;
  }
  last_due_s_ = due;
  queue_.emplace(due, Pending{{message.begin(), message.end()}, faults});
  ++stats_.messages;
}

double LinkShaper::next_due_s() const {
  return queue_.empty() ? std::numeric_limits<double>::infinity() : queue_.begin()->first;
}

void LinkShaper::pop_due(double t_s, const std::function<void(std::span<const std::uint8_t>)>& send) {
  if (!options_.byte_stream) {
    while (!queue_.empty() && queue_.begin()->first <= t_s) {
      auto node = queue_.extract(queue_.begin());
      deliver(node.mapped().bytes, node.mapped().faults, send);
    }
    return;
  }
  joined_.clear();
  LinkFaults faults;
  while (!queue_.empty() && queue_.begin()->first <= t_s) {
    const Pending& p = queue_.begin()->second;
    joined_.insert(joined_.end(), p.bytes.begin(), p.bytes.end());
    faults = p.faults;
    queue_.erase(queue_.begin());
  }
  for (std::size_t at = 0; at < joined_.size();) {
    const auto span = options_.max_datagram_bytes - options_.min_datagram_bytes + 1;
    const std::size_t cut = options_.min_datagram_bytes + static_cast<std::size_t>(rng_.next_u64() % span);
    const std::size_t n = std::min(cut, joined_.size() - at);
    deliver(std::span(joined_).subspan(at, n), faults, send);
    at += n;
  }
}

void LinkShaper::deliver(std::span<const std::uint8_t> bytes, const LinkFaults& faults,
                         const std::function<void(std::span<const std::uint8_t>)>& send) {
  if (faults.loss_probability > 0.0 && rng_.uniform() < faults.loss_probability) {
    ++stats_.datagrams_lost;
    return;
  }
  datagram_.assign(bytes.begin(), bytes.end());
  if (faults.corrupt_probability > 0.0) {
    for (std::uint8_t& b : datagram_) {
      if (rng_.uniform() >= faults.corrupt_probability) continue;
      b ^= static_cast<std::uint8_t>(1U << (rng_.next_u64() % 8));
      ++stats_.bytes_corrupted;
    }
  }
  ++stats_.datagrams;
  send(datagram_);
}

}  // namespace pipescan::sim
