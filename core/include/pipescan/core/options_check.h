#pragma once
// The messages of every validate() function: "Struct::field = value: rule" (OptionsCheck collects them,
// add_error appends one), and the constructors' rejection of invalid options (throw_if_invalid).
// Shared by core and io; not part of the API.
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace pipescan::core::detail {

class OptionsCheck {
 public:
  explicit OptionsCheck(std::string_view type) : type_(type) {}

  template <class T>
  void rule(std::string_view field, const T& value, bool ok, std::string_view rule_text) {
    if (ok) return;
    std::ostringstream text;
    text << type_ << "::" << field << " = " << value << ": " << rule_text;
    messages_.push_back(text.str());
  }
  void add(const std::vector<std::string>& more) {
    messages_.insert(messages_.end(), more.begin(), more.end());
  }
  const std::vector<std::string>& messages() const { return messages_; }

 private:
  std::string type_;
  std::vector<std::string> messages_;
};

// Appends "type::field = value: rule" to errors.
template <class T>
void add_error(std::vector<std::string>& errors, std::string_view type, std::string_view field,
               const T& value, std::string_view rule) {
  std::ostringstream text;
  text << type << "::" << field << " = " << value << ": " << rule;
  errors.push_back(text.str());
}

// Constructors reject invalid options with every broken rule in the message.
inline void throw_if_invalid(const std::vector<std::string>& messages) {
  if (messages.empty()) return;
  std::string text;
  for (const std::string& m : messages) {
    if (!text.empty()) text += "; ";
    text += m;
  }
  throw std::invalid_argument(text);
}

}  // namespace pipescan::core::detail
