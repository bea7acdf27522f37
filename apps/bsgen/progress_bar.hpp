#pragma once
// The CLI's progress display: a redrawn bar on a terminal, one line per finished stage otherwise (logs, CI).
// Every report is also a cancellation checkpoint: after Ctrl-C it throws bsgen::Cancelled (stages call it outside
// their parallel regions), so the run unwinds between steps.

#include <chrono>
#include <cstdio>
#include <string>
#include <string_view>

#include <unistd.h>

#include "bsgen/core/cancellation.hpp"
#include "bsgen/core/progress.hpp"

namespace bsgen::cli {

class ProgressBar final : public Progress {
public:
  explicit ProgressBar(bool quiet) : quiet_(quiet), tty_(::isatty(STDERR_FILENO) != 0) {}

  void begin(std::string_view stage) override {
    throw_if_cancelled();
    stage_ = stage;
    last_draw_ = {};
    start_ = std::chrono::steady_clock::now();
    if (!quiet_ && tty_) draw(0.0);
  }
  void update(double fraction) override {
    throw_if_cancelled();
    if (quiet_ || !tty_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_draw_ < std::chrono::milliseconds(100)) return; // keep redraws cheap
    last_draw_ = now;
    draw(fraction);
  }
  void end(double seconds, std::string_view detail) override {
    throw_if_cancelled();
    if (quiet_) return;
    if (tty_) std::fputs("\r\033[K", stderr);
    std::fprintf(stderr, "  %-10s %7.3f s  %.*s\n", stage_.c_str(), seconds, static_cast<int>(detail.size()),
                 detail.data());
  }

private:
  void draw(double fraction) {
    constexpr int width = 30;
    fraction = fraction < 0 ? 0 : (fraction > 1 ? 1 : fraction);
    const int filled = static_cast<int>(fraction * width + 0.5);
    // ETA by linear extrapolation of the stage's elapsed time, once a few percent are done.
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    char eta[32] = "";
    if (fraction > 0.02 && fraction < 1) std::snprintf(eta, sizeof eta, "  ETA %.0f s", elapsed * (1 / fraction - 1));
    std::fprintf(stderr, "\r\033[K  %-10s [%s%s] %3.0f%%%s", stage_.c_str(), std::string(filled, '#').c_str(),
                 std::string(width - filled, ' ').c_str(), fraction * 100.0, eta);
    std::fflush(stderr);
  }

  bool quiet_;
  bool tty_;
  std::string stage_;
  std::chrono::steady_clock::time_point last_draw_{};
  std::chrono::steady_clock::time_point start_{};
};

} // namespace bsgen::cli
