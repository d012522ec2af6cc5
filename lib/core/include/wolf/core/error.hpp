#pragma once
// Error types shared by every WOLF module.
//
// Input problems (scenario, config, command-line overrides) are collected as
// located diagnostics and thrown together as one InputError, so a user sees
// every mistake of a file at once. Failures of a run that had valid input
// (integrator failure, unwritable result) are RunError.
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace wolf {

// One located input problem, printed as `FILE:LINE:COL: key.path: message`.
struct Diagnostic {
  std::string file;
  int line = 0;    // 1-based; 0 when unknown
  int column = 0;  // 1-based; 0 when unknown
  std::string key_path;
  std::string message;

  std::string to_string() const;
};

// Where each key path of an input document was read from, kept with what was
// read, so that a check made later (when a game is built from it) is located
// like the reader's own: `FILE:LINE:COL` or `--set[i]:1:COL`.
class SourceMap {
 public:
  explicit SourceMap(std::string file = {}) : file_(std::move(file)) {}
  void record(const std::string& key_path, Diagnostic where);
  // A diagnostic at key_path, or at its nearest recorded ancestor
  // ("a.b[2].c", "a.b[2]", "a.b", "a", the document ""), or naming the file.
  Diagnostic at(const std::string& key_path, const std::string& message) const;

 private:
  std::string file_;
  std::map<std::string, Diagnostic> where_;
};

// A number as messages print it (12 significant digits).
std::string format_number(double v);
// Text as messages quote it, on one line: 'text', control characters
// escaped (\n, \xNN), cut after 60 characters.
std::string quote(const std::string& text);

class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<Diagnostic> diagnostics);
  explicit InputError(const std::string& message);
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace wolf
