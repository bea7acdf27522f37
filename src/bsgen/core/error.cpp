#include "bsgen/core/error.hpp"

namespace bsgen {

namespace {
std::string located(const std::string& file, std::size_t line, const std::string& message) {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  if (!s.empty()) s += ": ";
  return s + message;
}
} // namespace

InputError::InputError(std::string file, std::size_t line, const std::string& message)
    : std::runtime_error(located(file, line, message)), file_(std::move(file)), line_(line), message_(message) {}

void Diagnostics::warn(const std::string& file, std::size_t line, const std::string& message) {
  warnings.push_back(located(file, line, message));
}

} // namespace bsgen
