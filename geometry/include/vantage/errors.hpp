#pragma once
// The project's error type, one for every module and the CLI (which exits 2 on
// it). Bad input is reported as `file:line: field: what is wrong (got X)`.
// Programming errors are assertions; algorithm outcomes are values.

#include <stdexcept>
#include <string>

namespace vantage {

// Thrown for invalid user input (scene, layout, as-built files, CLI values).
// `line` is 1-based; 0 means "no line information" and is omitted from what(),
// as is the file when empty (a command-line value: "--k: must be >= 1 (got 0)").
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, std::string field, std::string problem);

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  int line_;
  std::string field_;
  std::string problem_;
};

}  // namespace vantage
