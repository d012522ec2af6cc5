#include "wolf/core/error.hpp"

#include <cctype>
#include <sstream>

namespace wolf {
namespace {

std::string join(const std::vector<Diagnostic>& diagnostics) {
  std::string text;
  for (const auto& d : diagnostics) {
    if (!text.empty()) text += '\n';
    text += d.to_string();
  }
  return text;
}

}  // namespace

std::string format_number(double v) {
  std::ostringstream text;
  text.precision(12);
  text << v;
  return text.str();
}

std::string quote(const std::string& text) {
  constexpr std::size_t kMaxShown = 60;
  std::string out = "'";
  for (std::size_t i = 0; i < text.size() && i < kMaxShown; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      out += "\\n";
    } else if (std::iscntrl(c)) {
      out += "\\x" + std::string(1, "0123456789abcdef"[c >> 4]) + "0123456789abcdef"[c & 15];
    } else {
      out += static_cast<char>(c);
    }
  }
  if (text.size() > kMaxShown) out += "...";
  return out + "'";
}

std::string Diagnostic::to_string() const {
  std::ostringstream text;
  text << file;
  if (line > 0) text << ':' << line << ':' << column;
  text << ": ";
  if (!key_path.empty()) text << key_path << ": ";
  text << message;
  return text.str();
}

void SourceMap::record(const std::string& key_path, Diagnostic where) {
  where.key_path = key_path;
  where_.insert_or_assign(key_path, std::move(where));
}

Diagnostic SourceMap::at(const std::string& key_path, const std::string& message) const {
  std::string path = key_path;
  for (;;) {
    const auto found = where_.find(path);
    if (found != where_.end()) {
      Diagnostic d = found->second;
      d.key_path = key_path;
      d.message = message;
      return d;
    }
    if (path.empty()) return {file_, 0, 0, key_path, message};
    const auto cut = path.find_last_of(".[");
    path.resize(cut == std::string::npos ? 0 : cut);
  }
}

InputError::InputError(std::vector<Diagnostic> diagnostics)
    : std::runtime_error(join(diagnostics)), diagnostics_(std::move(diagnostics)) {}

InputError::InputError(const std::string& message) : std::runtime_error(message) {}

}  // namespace wolf
