#pragma once
// The session that a command's inputs name: one session folder (its session.toml and recordings) or
// the recordings themselves, each placed by its content (Ping360 log, Ping1D log, .tlog). Two
// recordings of one role are an error naming both; so is an input of no known kind.
#include <optional>
#include <string>
#include <vector>

#include "pipescan/io/session/session_folder.h"

namespace pipescan::app {

// inputs: the paths to read (after the spool); names: the same inputs as given, for messages. Errors
// are printed after `who` and give nullopt.
std::optional<io::Session> session_of_inputs(const std::vector<std::string>& inputs,
                                             const std::vector<std::string>& names, const std::string& who);

}  // namespace pipescan::app
