#pragma once
// Error and diagnostic types shared by every stage.
//
// Readers throw InputError (file:line: problem); impossible options throw OptionError. The CLI maps both to exit
// code 2. Warnings are collected in a Diagnostics object that the caller owns (no global logger state in the library).

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace bsgen {

/// Malformed or invalid input data. what() is "file:line: message" (line omitted when 0).
class InputError : public std::runtime_error {
public:
  InputError(std::string file, std::size_t line, const std::string& message);
  const std::string& file() const noexcept { return file_; }
  std::size_t line() const noexcept { return line_; }
  /// The message without the "file:line: " prefix.
  const std::string& message() const noexcept { return message_; }

private:
  std::string file_;
  std::size_t line_;
  std::string message_;
};

/// An option value that cannot be honoured (e.g. a non-positive size, an unknown name).
class OptionError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// An option that the data cannot satisfy, with the nearest value that works (in the unit of the stage that threw,
/// e.g. a triangle count), so that callers can restate it in the user's terms.
class FeasibilityError : public OptionError {
public:
  FeasibilityError(const std::string& message, long long nearest) : OptionError(message), nearest_(nearest) {}
  long long nearest() const noexcept { return nearest_; }

private:
  long long nearest_;
};

/// Collects warnings emitted while reading or processing; the caller decides how to print them.
struct Diagnostics {
  std::vector<std::string> warnings;
  void warn(std::string message) { warnings.push_back(std::move(message)); }
  void warn(const std::string& file, std::size_t line, const std::string& message);
};

} // namespace bsgen
