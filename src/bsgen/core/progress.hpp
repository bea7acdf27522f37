#pragma once
// Progress reporting for long runs. The library never prints: stages report to a Progress object that the caller
// owns (the CLI draws a bar on a terminal and one line per stage otherwise). Null pointers mean "no reporting".

#include <string_view>

namespace bsgen {

class Progress {
public:
  virtual ~Progress() = default;
  /// A new stage starts (e.g. "simplify").
  virtual void begin(std::string_view stage) = 0;
  /// Fraction of the current stage done, in [0, 1]; may be called often.
  virtual void update(double fraction) = 0;
  /// The current stage ended after `seconds`; `detail` is a short human-readable result ("600 triangles").
  virtual void end(double seconds, std::string_view detail) = 0;
};

} // namespace bsgen
