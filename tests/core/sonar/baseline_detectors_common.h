#pragma once
#include <cstdint>
#include <vector>

namespace pipescan::core::testing {

// 666 samples of low noise-free background, ring-down in the first 15, a return from `at` on.
inline std::vector<std::uint8_t> ring_and_return(std::size_t at, std::uint8_t level) {
  std::vector<std::uint8_t> v(666, 12);
  for (std::size_t i = 0; i < 15; ++i) v[i] = 255;
  for (std::size_t i = at; i < at + 10; ++i) v[i] = level;
  return v;
}

}  // namespace pipescan::core::testing
