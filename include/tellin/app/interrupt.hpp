#pragma once
// SIGTERM, SIGINT and SIGHUP (a cluster's scancel or time limit, Ctrl-C, a
// closed terminal) as a request to stop, not a kill: the handler only records the signal; a long loop polls
// interrupt_requested() between steps, writes its checkpoint and ends with
// the conventional exit code 128 + signal (143, 130, 129), so that a rerun
// continues from that very step. Code that cannot checkpoint where it polls
// (e.g. bed preparation) throws `interrupted`, which guarded_main turns into
// the same exit code.
#include <tellin/core/error.hpp>

#include <fmt/core.h>

#include <csignal>

namespace tellin::app {

namespace detail {
inline volatile std::sig_atomic_t pending_signal = 0;
extern "C" inline void record_signal(int sig) { pending_signal = sig; }
}  // namespace detail

/// Thrown where a loop stops for a signal without a checkpoint to write.
struct interrupted : error {
    int signal;
    explicit interrupted(int sig, const std::string& what) : error(what), signal(sig) {}
};

/// Route SIGTERM, SIGINT and SIGHUP to the flag (idempotent).
inline void install_interrupt_handlers() {
    struct sigaction sa {};
    sa.sa_handler = detail::record_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;  // no SA_RESTART: a blocking wait (a bed lock) returns
    sigaction(SIGTERM, &sa, nullptr);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGHUP, &sa, nullptr);
}

/// The signal received (SIGTERM, SIGINT, SIGHUP) or 0.
[[nodiscard]] inline int interrupt_requested() { return detail::pending_signal; }

[[nodiscard]] inline const char* signal_name(int sig) {
    return sig == SIGTERM ? "SIGTERM" : sig == SIGINT ? "SIGINT" : sig == SIGHUP ? "SIGHUP" : "a signal";
}

/// The conventional exit code of a process stopped by `sig`.
[[nodiscard]] inline int exit_code_for(int sig) { return 128 + sig; }

/// Throw `interrupted` if a signal came, saying what was abandoned.
inline void throw_if_interrupted(const char* what) {
    if (const int sig = interrupt_requested())
        throw interrupted(sig, fmt::format("{} received during {}; nothing of it was kept", signal_name(sig), what));
}

}  // namespace tellin::app
