#pragma once
// Two independent jobs at once, one per core, for stages that have exactly two big independent parts.

#include <exception>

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

} // namespace bsgen
