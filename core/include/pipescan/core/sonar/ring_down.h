#pragma once
// The transducer's ring-down at the start of a Ping360 profile: the receiver saturates (>= 250
// counts) within the first samples after transmit, then decays. Where it stays at or above a level,
// no echo can be told from it: a wall nearer than that is hidden (high gain in a small pipe).
// Pure functions of the samples; no state.
#include <cstddef>
#include <cstdint>
#include <span>

namespace pipescan::core {

// A profile saturates this high ...
inline constexpr std::uint8_t kRingDownSaturation = 250;
// ... within this many first samples when its ring-down is there at all.
inline constexpr std::size_t kRingDownSaturationWithin = 20;

// The first sample below `level` after the ring-down's saturated start (or after the first
// kRingDownSaturationWithin samples, when none of them saturates); intensity.size() when the
// profile never falls below `level`.
std::size_t ring_down_end_sample(std::span<const std::uint8_t> intensity, int level);

}  // namespace pipescan::core
