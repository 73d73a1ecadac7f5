#include "vantage/errors.hpp"

#include <utility>

namespace vantage {
namespace {

std::string Format(const std::string& file, int line, const std::string& field,
                   const std::string& problem) {
  // Appends one piece at a time: GCC 12 warns (-Wrestrict, a false positive) on
  // chained operator+ here.
  std::string out;
  // Without a file (a command-line value) the message starts at the field.
  if (!file.empty() || line > 0) {
    out.append(file);
    if (line > 0) out.append(":").append(std::to_string(line));
    out.append(": ");
  }
  if (!field.empty()) out.append(field).append(": ");
  out.append(problem);
  return out;
}

}  // namespace

InputError::InputError(std::string file, int line, std::string field, std::string problem)
    : std::runtime_error(Format(file, line, field, problem)),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)),
      problem_(std::move(problem)) {}

}  // namespace vantage
