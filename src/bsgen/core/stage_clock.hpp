#pragma once
// Times one pipeline stage (or one step of a stage), records it in a timing list and reports it to the Progress
// sink. Below the stages so that every stage times its steps the same way.

#include <chrono>
#include <string>
#include <string_view>
#include <vector>

#include "bsgen/core/progress.hpp"

namespace bsgen {

struct StageTiming {
  std::string stage;
  double seconds = 0.0;
};

/// Starts the stage on construction (progress->begin); done() records the wall time and reports it with a detail.
class StageClock {
public:
  StageClock(Progress* p, std::vector<StageTiming>& timings, std::string name)
      : progress_(p), timings_(timings), name_(std::move(name)), t0_(std::chrono::steady_clock::now()) {
    if (progress_) progress_->begin(name_);
  }
  void done(std::string_view detail) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    timings_.push_back({name_, s});
    if (progress_) progress_->end(s, detail);
  }

private:
  Progress* progress_;
  std::vector<StageTiming>& timings_;
  std::string name_;
  std::chrono::steady_clock::time_point t0_;
};

} // namespace bsgen
