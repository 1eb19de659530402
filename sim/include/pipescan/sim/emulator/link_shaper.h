#pragma once
// One outgoing link of the emulator: messages wait until their time plus any injected delay and
// jitter; a byte-stream link (a sonar's serial-to-UDP bridge) joins what falls due together and cuts
// it into datagrams at random points, as a bridge's reads do; datagrams are lost and bytes flipped
// at the faults' rates. Deterministic for a seed; not thread-safe.
#include <cstdint>
#include <functional>
#include <map>
#include <span>
#include <vector>

#include "pipescan/sim/emulator/fault_plan.h"
#include "pipescan/sim/random.h"

namespace pipescan::sim {

struct LinkOptions {
  bool byte_stream = false;
  std::size_t min_datagram_bytes = 16, max_datagram_bytes = 512;  // a byte stream's cuts
  double baud = 0.0;  // a serial line's rate (10 bits a byte, one message after another); 0: none
};

struct LinkStats {
  std::uint64_t messages = 0, datagrams = 0, datagrams_lost = 0, bytes_corrupted = 0;
};

class LinkShaper {
 public:
  LinkShaper(const LinkOptions& options, std::uint64_t seed);
  // A message due at t_s, under the faults in force then.
  void push(double t_s, std::span<const std::uint8_t> message, const LinkFaults& faults);
  // Hands each datagram due by t_s to send, in order.
  void pop_due(double t_s, const std::function<void(std::span<const std::uint8_t>)>& send);
  double next_due_s() const;
  const LinkStats& stats() const { return stats_; }

 private:
  struct Pending {
    std::vector<std::uint8_t> bytes;
    LinkFaults faults;
  };
  void deliver(std::span<const std::uint8_t> bytes, const LinkFaults& faults,
               const std::function<void(std::span<const std::uint8_t>)>& send);
  LinkOptions options_;
  Rng rng_;
  std::multimap<double, Pending> queue_;
  double last_due_s_ = 0.0, line_free_s_ = 0.0;
  std::vector<std::uint8_t> joined_, datagram_;
  LinkStats stats_;
};

}  // namespace pipescan::sim
