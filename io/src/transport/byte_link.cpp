#include "pipescan/io/transport/byte_link.h"

#include <poll.h>

#include <algorithm>
#include <array>

namespace pipescan::io {

bool wait_readable(std::span<const int> fds, std::chrono::microseconds timeout) {
  std::array<pollfd, kMaxWaitLinks> polled{};
  const std::size_t n = std::min(fds.size(), polled.size());
  for (std::size_t i = 0; i < n; ++i) polled[i] = {fds[i], POLLIN, 0};
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(timeout.count() / 1'000'000);
  ts.tv_nsec = static_cast<long>(timeout.count() % 1'000'000) * 1000;
  return ::ppoll(polled.data(), n, &ts, nullptr) > 0;
}

}  // namespace pipescan::io
