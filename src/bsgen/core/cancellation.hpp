#pragma once
// Cooperative cancellation of a run by SIGINT/SIGTERM (Ctrl-C). The signal handler only sets a flag (all a handler may
// safely do); the run notices it at the next checkpoint (a progress report, the next output file) and unwinds with
// Cancelled, so that every temporary output file is removed by its owner's destructor and no partial file is left.
//
// The flag is process-wide state by necessity: a signal handler cannot reach any object. It is written only by the
// handler (and by request_cancellation for tests) and is a lock-free atomic, so reading it is async-signal- and
// thread-safe. Library code that never calls install_cancellation_handlers() sees it false forever.

#include <stdexcept>

namespace bsgen {

/// The run was interrupted by a signal. what() names the signal; signal_number() is it (SIGINT = 2, SIGTERM = 15), so
/// the CLI exits with the shell's convention 128 + signal (130 for Ctrl-C).
class Cancelled : public std::runtime_error {
public:
  explicit Cancelled(int signal_number);
  int signal_number() const noexcept { return signal_; }

private:
  int signal_;
};

/// Installs handlers for SIGINT and SIGTERM that request cancellation. Each handler fires once (SA_RESETHAND): a
/// second Ctrl-C terminates the process at once, as users expect when the first one seems to be ignored.
/// Throws std::runtime_error if sigaction fails.
void install_cancellation_handlers();

/// Requests cancellation as if `signal_number` had arrived (tests; async-signal-safe).
void request_cancellation(int signal_number) noexcept;

/// Forgets a request (tests that called request_cancellation; a CLI run never clears it).
void clear_cancellation() noexcept;

/// The signal that requested cancellation, or 0 when none did.
int cancellation_signal() noexcept;

/// Throws Cancelled when cancellation was requested; otherwise does nothing (cheap: one atomic load).
void throw_if_cancelled();

} // namespace bsgen
