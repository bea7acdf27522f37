#include "bsgen/core/cancellation.hpp"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <string>

#include <signal.h>

namespace bsgen {

namespace {

// The signal number that asked to stop, 0 while none did (see the header for why this is process-wide).
std::atomic<int> requested_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" void on_cancel_signal(int sig) { requested_signal.store(sig, std::memory_order_relaxed); }

std::string signal_name(int sig) {
  if (sig == SIGINT) return "SIGINT";
  if (sig == SIGTERM) return "SIGTERM";
  return "signal " + std::to_string(sig);
}

} // namespace

Cancelled::Cancelled(int signal_number)
    : std::runtime_error("interrupted by " + signal_name(signal_number) + "; no partial output file was left"),
      signal_(signal_number) {}

void install_cancellation_handlers() {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_cancel_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND | SA_RESTART;
  for (int sig : {SIGINT, SIGTERM})
    if (sigaction(sig, &sa, nullptr) != 0)
      throw std::runtime_error("cannot install the " + signal_name(sig) + " handler: " + std::strerror(errno));
}

void request_cancellation(int signal_number) noexcept { requested_signal.store(signal_number); }

void clear_cancellation() noexcept { requested_signal.store(0); }

int cancellation_signal() noexcept { return requested_signal.load(std::memory_order_relaxed); }

void throw_if_cancelled() {
  if (const int sig = cancellation_signal()) throw Cancelled(sig);
}

} // namespace bsgen
