#pragma once
// Error types shared by every WOLF module.
//
// Input problems (scenario, config, command-line overrides) are collected as
// located diagnostics and thrown together as one InputError, so a user sees
// every mistake of a file at once. Failures of a run that had valid input
// (integrator failure, unwritable result) are RunError.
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
