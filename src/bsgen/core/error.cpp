#include "bsgen/core/error.hpp"

#include <fmt/format.h>

namespace bsgen {

namespace {
std::string located(const std::string& file, std::size_t line, const std::string& message) {
  if (file.empty()) return line > 0 ? fmt::format("{}: {}", line, message) : message;
  return line > 0 ? fmt::format("{}:{}: {}", file, line, message) : fmt::format("{}: {}", file, message);
}
} // namespace

InputError::InputError(std::string file, std::size_t line, const std::string& message)
    : std::runtime_error(located(file, line, message)), file_(std::move(file)), line_(line), message_(message) {}

void Diagnostics::warn(const std::string& file, std::size_t line, const std::string& message) {
  warnings.push_back(located(file, line, message));
}

} // namespace bsgen
