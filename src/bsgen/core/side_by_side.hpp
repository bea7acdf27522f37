#pragma once
// Two independent jobs at once, one per core, for stages that have exactly two big independent parts; or a list of
// jobs handed to whichever thread is free.

#include <exception>
#include <functional>
#include <span>
#include <vector>

namespace bsgen {

/// Runs a() and b() in two OpenMP sections (concurrently when two threads are available) and returns when both are
/// done. An exception may not leave an OpenMP section, so each is caught there and the first (a's before b's) is
/// rethrown after both have finished. The callables must not touch the same data.
template <class A, class B> void run_side_by_side(A&& a, B&& b) {
  std::exception_ptr error[2];
#pragma omp parallel sections num_threads(2)
  {
#pragma omp section
    try {
      a();
    } catch (...) {
      error[0] = std::current_exception();
    }
#pragma omp section
    try {
      b();
    } catch (...) {
      error[1] = std::current_exception();
    }
  }
  for (const auto& e : error)
    if (e) std::rethrow_exception(e);
}

/// Runs independent jobs on the available threads, each taken by whichever thread is free, in list order (put the
/// longest first). An exception may not leave an OpenMP region, so each is caught there and the first in list order
/// is rethrown after all have finished. The jobs must not touch the same data.
inline void run_jobs(std::span<const std::function<void()>> jobs) {
  std::vector<std::exception_ptr> error(jobs.size());
  const long n = static_cast<long>(jobs.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (long i = 0; i < n; ++i) {
    try {
      jobs[i]();
    } catch (...) {
      error[i] = std::current_exception();
    }
  }
  for (const auto& e : error)
    if (e) std::rethrow_exception(e);
}

} // namespace bsgen
