#pragma once
// Paths removed when SIGINT, SIGTERM, SIGHUP or SIGPIPE ends the process: the handler unlinks them,
// newest first (a folder after its files), then dies of the same signal. Async-signal-safe; a
// signal the caller ignores stays ignored. SIGKILL cannot be caught: the next spool removes those.
#include <filesystem>

namespace pipescan::app {

void remove_at_signal(const std::filesystem::path& path);  // a file or an empty folder
void forget_at_signal();                                   // the spool removed them itself

}  // namespace pipescan::app
