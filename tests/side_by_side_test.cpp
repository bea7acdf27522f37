// Independent jobs on the available threads (core/side_by_side.hpp): every job runs once, both of a pair run, and the
// first error in list order is rethrown only after all jobs have finished.
#include <atomic>
#include <stdexcept>

#include <gtest/gtest.h>

#include "bsgen/core/side_by_side.hpp"

namespace bsgen {
namespace {

TEST(RunJobs, EveryJobRunsOnce) {
  std::vector<std::atomic<int>> runs(9);
  std::vector<std::function<void()>> jobs;
  for (std::size_t i = 0; i < runs.size(); ++i)
    jobs.push_back([&runs, i] { runs[i].fetch_add(1); });
  run_jobs(jobs);
  for (const auto& r : runs)
    EXPECT_EQ(r.load(), 1);
  run_jobs({}); // nothing to do
}

TEST(RunJobs, FirstErrorInListOrderAfterAllFinished) {
  std::atomic<int> finished{0};
  const std::vector<std::function<void()>> jobs{[&] { finished.fetch_add(1); },
                                                [&] {
                                                  finished.fetch_add(1);
                                                  throw std::runtime_error("second");
                                                },
                                                [&] { finished.fetch_add(1); },
                                                [&] {
                                                  finished.fetch_add(1);
                                                  throw std::logic_error("fourth");
                                                }};
  try {
    run_jobs(jobs);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "second");
  }
  EXPECT_EQ(finished.load(), 4);
}

TEST(RunSideBySide, BothRunAndTheFirstErrorWins) {
  int a = 0, b = 0;
  run_side_by_side([&] { a = 1; }, [&] { b = 2; });
  EXPECT_EQ(a + b, 3);
  EXPECT_THROW(run_side_by_side([] { throw std::invalid_argument("a"); }, [&] { b = 5; }), std::invalid_argument);
  EXPECT_EQ(b, 5);
}

} // namespace
} // namespace bsgen
