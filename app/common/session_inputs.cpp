#include "session_inputs.h"

#include <filesystem>
#include <iostream>
#include <map>

namespace pipescan::app {

std::optional<io::Session> session_of_inputs(const std::vector<std::string>& inputs,
                                             const std::vector<std::string>& names, const std::string& who) {
  if (inputs.size() == 1 && std::filesystem::is_directory(inputs[0])) {
    auto s = io::read_session(inputs[0]);
    if (!s) {
      std::cerr << who << io::to_string(s.error()) << "\n";
      return std::nullopt;
    }
    return *s;
  }
  io::Session session;
  session.folder = std::filesystem::current_path();
  std::map<std::string, std::string> given;  // role -> the argument that filled it
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    std::optional<std::filesystem::path>* slot = nullptr;
    const char* role = "";
    switch (io::recording_kind(inputs[k])) {
      case io::RecordingKind::Ping360Log:
        slot = &session.ping360, role = "Ping360";
        break;
      case io::RecordingKind::Ping1dLog:
        slot = &session.ping1d, role = "Ping1D";
        break;
      case io::RecordingKind::Tlog:
        slot = &session.telemetry, role = "telemetry";
        break;
      default:
        std::cerr << who << names[k] << ": not a Ping Viewer log or .tlog\n";
        return std::nullopt;
    }
    if (*slot) {  // never a silent choice between two
      std::cerr << who << "two " << role << " logs, " << given[role] << " and " << names[k] << ": give one\n";
      return std::nullopt;
    }
    *slot = inputs[k];
    given[role] = names[k];
  }
  return session;
}

}  // namespace pipescan::app
