#pragma once
// Helpers of the fort.15 reader's unit tests and of its end-to-end tests on the shared files.

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace bsgen::test {

/// 1-based number of the first line containing `needle`.
inline std::size_t line_of(const std::vector<std::string>& lines, const std::string& needle) {
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (lines[i].find(needle) != std::string::npos) return i + 1;
  ADD_FAILURE() << "no line contains " << needle;
  return 0;
}

/// `text` with each line cut at its first "!" (the comments removed).
inline std::string strip_comments(const std::string& text) {
  std::string out;
  for (const auto& l : test::split_lines(text))
    out += l.substr(0, l.find('!')) + "\n";
  return out;
}

/// Expects an InputError whose location is `line` and whose message contains `part` and names the line.
template <class F> void expect_fort15_error(F&& f, std::size_t line, const std::string& part) {
  if (const auto e = test::expect_input_error(f, line, part)) {
    EXPECT_NE(std::string(e->what()).find(":" + std::to_string(line) + ":"), std::string::npos) << e->what();
  }
}

} // namespace bsgen::test
