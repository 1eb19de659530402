#include "pipescan/core/sonar/ring_down.h"

#include <algorithm>

namespace pipescan::core {

std::size_t ring_down_end_sample(std::span<const std::uint8_t> x, int level) {
  std::size_t i = 0;
  const std::size_t head = std::min(x.size(), kRingDownSaturationWithin);
  while (i < head && x[i] < kRingDownSaturation) ++i;
  while (i < x.size() && x[i] >= level) ++i;
  return i;
}

}  // namespace pipescan::core
