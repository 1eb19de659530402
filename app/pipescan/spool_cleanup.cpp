#include "spool_cleanup.h"

#include <limits.h>
#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstring>

namespace pipescan::app {
namespace {

constexpr std::size_t kMaxPaths = 16;  // a folder and one copy per log argument
constexpr std::array<int, 4> kSignals = {SIGINT, SIGTERM, SIGHUP, SIGPIPE};

// Fixed storage: the handler may not allocate. A path is published by bumping the count after it
// is written, so the handler never reads a half-written one.
std::array<std::array<char, PATH_MAX>, kMaxPaths> g_paths;
std::atomic<std::size_t> g_count{0};
std::atomic<bool> g_installed{false};

extern "C" void remove_and_die(int sig) {
  for (std::size_t k = g_count.load(); k-- > 0;) {
    if (::unlink(g_paths[k].data()) != 0) ::rmdir(g_paths[k].data());
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

void install() {
  if (g_installed.exchange(true)) return;
  for (int sig : kSignals) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) != 0 || old.sa_handler == SIG_IGN) continue;
    struct sigaction now {};
    now.sa_handler = remove_and_die;
    sigemptyset(&now.sa_mask);
    for (int other : kSignals) sigaddset(&now.sa_mask, other);
    ::sigaction(sig, &now, nullptr);
  }
}

}  // namespace

void remove_at_signal(const std::filesystem::path& path) {
  const std::string text = path.string();
  const std::size_t k = g_count.load();
  if (k >= kMaxPaths || text.size() >= PATH_MAX) return;  // the next run's stale sweep removes it
  std::memcpy(g_paths[k].data(), text.c_str(), text.size() + 1);
  g_count.store(k + 1);
  install();
}

void forget_at_signal() { g_count.store(0); }

}  // namespace pipescan::app
